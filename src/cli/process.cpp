#include "process.hpp"

#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <iostream>
#include <streambuf>

#include "ccflutter/io/files.hpp"

namespace ccflutter::cli {

namespace {

std::atomic<bool> g_stop{false};
std::atomic<bool> g_graceful{false};
std::atomic<int> g_signal{0};
std::atomic<const char*> g_note{""};

const char* signal_name(int sig) {
  switch (sig) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    case SIGHUP: return "SIGHUP";
    default: return "a signal";
  }
}

void say(const char* text) {  // async-signal-safe
  std::size_t n = std::strlen(text);
  while (n > 0) {
    const ssize_t w = ::write(2, text, n);
    if (w <= 0) return;
    text += w;
    n -= static_cast<std::size_t>(w);
  }
}

extern "C" void on_signal(int sig) {
  g_signal.store(sig);
  if (g_graceful.load() && !g_stop.exchange(true)) return;  // the run stops and keeps its cases
  io::remove_temporaries_in_progress();
  say("\nccflutter: interrupted by ");
  say(signal_name(sig));
  say(g_note.load());
  say("\n");
  ::_exit(130);
}

/// std::cout's buffer: write(2) to descriptor 1, remembering the first error.
class CheckedOutput : public std::streambuf {
 public:
  CheckedOutput() { setp(buffer_, buffer_ + sizeof buffer_); }
  int error() const { return error_; }

 protected:
  int_type overflow(int_type ch) override {
    if (!drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(ch, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(ch);
      pbump(1);
    }
    return traits_type::not_eof(ch);
  }
  int sync() override { return drain() ? 0 : -1; }

 private:
  bool drain() {
    const char* p = pbase();
    std::size_t n = static_cast<std::size_t>(pptr() - pbase());
    while (n > 0 && error_ == 0) {
      const ssize_t w = ::write(1, p, n);
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0) {
        error_ = w < 0 ? errno : EIO;
        break;
      }
      p += w;
      n -= static_cast<std::size_t>(w);
    }
    setp(buffer_, buffer_ + sizeof buffer_);  // after an error the rest is dropped
    return error_ == 0;
  }

  char buffer_[1 << 16];
  int error_ = 0;
};

CheckedOutput& checked_output() {
  // Never destroyed: std::cout is flushed once more when the process exits.
  static CheckedOutput* const buffer = new CheckedOutput;
  return *buffer;
}

}  // namespace

void install_signal_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;  // reads and writes carry on; waits poll the flag
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) sigaction(sig, &sa, nullptr);
  std::signal(SIGXFSZ, SIG_IGN);
}

void set_graceful(bool graceful) { g_graceful.store(graceful); }
void set_interrupt_note(const char* note) { g_note.store(note); }
const std::atomic<bool>& stop_flag() { return g_stop; }
const char* received_signal_name() {
  const int sig = g_signal.load();
  return sig == 0 ? "" : signal_name(sig);
}

void check_standard_output() { std::cout.rdbuf(&checked_output()); }

std::string standard_output_problem() {
  std::cout.flush();
  const int error = checked_output().error();
  if (error != 0) return std::strerror(error);
  if (std::cout.bad()) return "write error";
  return "";
}

}  // namespace ccflutter::cli
