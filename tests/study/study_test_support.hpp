#pragma once
// Helpers for the study-layer tests: paths of the test studies, temp files, error text.

#include <filesystem>
#include <fstream>
#include <string>

#include "ccflutter/core/error.hpp"

namespace ccflutter::testing {

/// A file under tests/data/studies/.
inline std::string study_file(const std::string& rel) {
  return std::string(CCFLUTTER_SOURCE_DIR) + "/tests/data/studies/" + rel;
}

inline std::string repo_file(const std::string& rel) {
  return std::string(CCFLUTTER_SOURCE_DIR) + "/" + rel;
}

inline std::string write_file(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path) << text;
  return path.string();
}

/// The message of the InputError f() throws ("" if it throws none).
template <class F>
std::string input_error(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace ccflutter::testing
