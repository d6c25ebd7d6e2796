#include "ccflutter/io/checksum.hpp"

#include <openssl/sha.h>

#include <cstdint>
#include <cstring>
#include <memory>

#include <fmt/format.h>

namespace ccflutter::io {

namespace {

// Incremental SHA-256 over a canonical serialisation: sizes and values little-endian.
// OpenSSL's SHA256_* functions, not EVP: EVP loads OpenSSL 3's default provider on first use,
// 1.2 ms of every process (issue 14); the digests are the same. (Deprecated in OpenSSL 3,
// kept by Debian's build.)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wdeprecated-declarations"
class Digest {
 public:
  Digest() {
    if (SHA256_Init(&ctx_) != 1) throw Error("OpenSSL: cannot initialise SHA-256");
  }
  void bytes(const void* data, std::size_t n) {
    if (n > 0 && SHA256_Update(&ctx_, data, n) != 1) throw Error("OpenSSL: SHA-256 update failed");
  }
  void u64(std::uint64_t v) {
    unsigned char b[8];
    for (int k = 0; k < 8; ++k) b[k] = static_cast<unsigned char>(v >> (8 * k));
    bytes(b, 8);
  }
  void i64(long long v) { u64(static_cast<std::uint64_t>(v)); }
  void real(double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    u64(bits);
  }
  void text(std::string_view s) {
    u64(s.size());
    bytes(s.data(), s.size());
  }
  void texts(const std::vector<std::string>& v) {
    u64(v.size());
    for (const auto& s : v) text(s);
  }
  void reals(const std::vector<double>& v) {
    u64(v.size());
    for (double x : v) real(x);
  }
  template <class Matrix, class F>
  void matrix(const Matrix& m, F&& element) {
    u64(static_cast<std::uint64_t>(m.rows()));
    u64(static_cast<std::uint64_t>(m.cols()));
    for (Eigen::Index i = 0; i < m.rows(); ++i)
      for (Eigen::Index j = 0; j < m.cols(); ++j) element(m(i, j));
  }
  std::string hex() {
    unsigned char out[SHA256_DIGEST_LENGTH];
    if (SHA256_Final(out, &ctx_) != 1) throw Error("OpenSSL: SHA-256 final failed");
    static constexpr char kHex[] = "0123456789abcdef";
    std::string h(2 * SHA256_DIGEST_LENGTH, '0');
    for (int k = 0; k < SHA256_DIGEST_LENGTH; ++k) {
      h[2 * k] = kHex[out[k] >> 4];
      h[2 * k + 1] = kHex[out[k] & 15];
    }
    return h;
  }

 private:
  SHA256_CTX ctx_;
};
#pragma GCC diagnostic pop

void add_tables(Digest& d, const stability::CaseResult& r) {
  d.u64(r.crossings.size());
  for (const auto& c : r.crossings) {
    d.text(c.mode);
    d.text(stability::to_string(c.kind));
    for (double x : {c.velocity, c.frequency, c.mach, c.damping_threshold}) d.real(x);
    d.u64(c.at_sweep_start ? 1 : 0);
  }
  d.u64(r.min_damping.size());
  for (const auto& m : r.min_damping) {
    d.text(m.mode);
    for (double x : {m.damping, m.velocity, m.required_structural_damping}) d.real(x);
  }
}

void add_complex(Digest& d, std::complex<double> x) {
  d.real(x.real());
  d.real(x.imag());
}

void add_crossing_modes(Digest& d, const std::vector<stability::CrossingMode>& modes) {
  d.text("crossing_modes");
  d.u64(modes.size());
  for (const auto& m : modes) {
    d.i64(m.crossing);
    d.text(m.mode);
    d.text(stability::to_string(m.kind));
    d.real(m.velocity);
    add_complex(d, m.eigenvalue);
    d.real(m.residual);
    d.real(m.semichord);
    d.u64(m.rigid_body_known ? 1 : 0);
    d.texts(m.coordinate);
    d.reals(m.station);
    for (const Eigen::VectorXcd* v : {&m.modal, &m.bending, &m.twist})
      d.matrix(*v, [&](const std::complex<double>& x) { add_complex(d, x); });
    add_complex(d, m.plunge);
    add_complex(d, m.pitch);
  }
}

void add_result(Digest& d, const stability::CaseResult& r) {
  d.text(stability::to_string(r.status));
  d.text(r.message);
  d.text(to_string(r.units));
  d.reals(r.velocity);
  d.reals(r.mach);
  d.texts(r.mode_label);
  d.reals(r.natural_frequency);
  d.matrix(r.eigenvalue,
           [&](const std::complex<double>& p) { d.real(p.real()), d.real(p.imag()); });
  auto real = [&](double x) { d.real(x); };
  d.matrix(r.damping, real);
  d.matrix(r.frequency, real);
  d.matrix(r.tracking_confidence, real);
  d.matrix(r.tracking_flagged, [&](int x) { d.i64(x); });
  add_tables(d, r);
  d.texts(r.notes);
  // Crossing modes (added with them; absent from older entries, whose checksums stay valid).
  if (!r.crossing_modes.empty()) add_crossing_modes(d, r.crossing_modes);
}

}  // namespace

struct Sha256::Impl {
  std::unique_ptr<void, void (*)(void*)> digest{new Digest, [](void* d) { delete static_cast<Digest*>(d); }};
  Digest& get() { return *static_cast<Digest*>(digest.get()); }
};
Sha256::Sha256() : impl_(std::make_unique<Impl>()) {}
Sha256::~Sha256() = default;
void Sha256::update(const void* data, std::size_t n) { impl_->get().bytes(data, n); }
std::string Sha256::hex() { return impl_->get().hex(); }

std::string sha256_hex(std::string_view bytes) {
  Digest d;
  d.bytes(bytes.data(), bytes.size());
  return d.hex();
}

std::string case_checksum(const ResultCase& c) {
  Digest d;
  d.text("ccflutter-case-v1");  // the serialisation's own version
  d.i64(c.index);
  d.text(c.id);
  d.text(c.key);
  d.text(c.resolved_yaml);
  d.u64(c.parameters.size());
  for (const auto& [k, v] : c.parameters) {
    d.text(k);
    d.text(v);
  }
  add_result(d, c.result);
  return d.hex();
}

}  // namespace ccflutter::io
