// ccflutter merge OUT.h5 SHARD.h5...: join the shard outputs of one study.
#include <filesystem>
#include <iostream>

#include <fmt/format.h>

#include "ccflutter/io/files.hpp"
#include "ccflutter/io/merge.hpp"
#include "commands.hpp"

namespace ccflutter::cli {

namespace {

// Whether `out` names the same file as `input` (also through links or other spellings).
bool same_file(const std::string& out, const std::string& input) {
  std::error_code ec;
  if (std::filesystem::equivalent(out, input, ec)) return true;
  return std::filesystem::weakly_canonical(out, ec) == std::filesystem::weakly_canonical(input, ec);
}

std::string command_line(const std::string& out, const std::vector<std::string>& shards) {
  std::string line = "ccflutter merge " + out;
  for (const auto& s : shards) line += " " + s;
  return line;
}

int merge(const std::string& out, const std::vector<std::string>& inputs) {
  for (const auto& input : inputs)
    if (same_file(out, input)) {
      std::cerr << "ccflutter merge: refusing to overwrite the input '" << input << "'\n";
      return kInvalidInput;
    }
  io::check_output_path(out, "merged file", "OUT", inputs, true);  // not a device, FIFO, input
  std::vector<io::ResultFile> shards;
  try {
    for (const auto& input : inputs) shards.push_back(io::read_result_file(input));
  } catch (const io::ResultFileError& e) {
    std::cerr << "ccflutter merge: " << e.what() << '\n';
    return kInvalidInput;
  }
  io::ResultFile merged = io::merge_shards(std::move(shards), inputs);  // InputError: exit 2
  merged.command_line = command_line(out, inputs);
  merged.created_utc = io::utc_now();
  io::write_result_file(out, merged);  // IoError: exit 3
  std::cout << fmt::format("{}: {} case(s) from {} shard(s){}\n", out, merged.cases.size(),
                           inputs.size(), merged.complete ? "" : ", incomplete");
  if (!merged.complete)
    std::cerr << "ccflutter merge: warning: the merged study is incomplete (a shard was incomplete "
                 "or some case indices are missing)\n";
  return kOk;
}

Command add_merge(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "merge", "Join the shard outputs (run --shard I/N) of one study into one file");
  auto out = std::make_shared<std::string>();
  auto inputs = std::make_shared<std::vector<std::string>>();
  sub->add_option("OUT", *out, "merged result file to write (HDF5); must not be one of the shards")
      ->required();
  sub->add_option("SHARD", *inputs, "shard result files of the same study (same study YAML)")
      ->required()
      ->expected(1, -1);
  sub->footer(
      "Cases are ordered by index; a case in two shards is an error. The merged file is marked "
      "complete only when every shard is complete and every case index is present.\n"
      "Exit codes: 0 written (also when incomplete: a warning on stderr); 2 a shard is unreadable "
      "or "
      "not a result file, shards of different studies, a repeated case, or OUT is an input; 3 I/O "
      "or "
      "internal error.");
  return {sub, [out, inputs] { return merge(*out, *inputs); }};
}

}  // namespace

const bool merge_registered = register_command(80, add_merge);

}  // namespace ccflutter::cli
