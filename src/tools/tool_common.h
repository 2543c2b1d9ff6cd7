#pragma once
// Small helpers shared by the offline tools in src/tools/ (evaluate_*, benchmark_*,
// render_dataset): files, directories, default paths, JSON strings, wall time for progress
// reports.
#include <sys/stat.h>

#include <chrono>
#include <string>

namespace cotton_rover {
namespace tools {

/// The path exists (file or directory).
inline bool exists(const std::string& f) {
  struct stat st;
  return stat(f.c_str(), &st) == 0;
}

/// Create `dir` and its missing parents (mode 0755); true when it exists afterwards.
inline bool makeDirs(const std::string& dir) {
  for (size_t slash = dir.find('/', 1); slash != std::string::npos; slash = dir.find('/', slash + 1))
    mkdir(dir.substr(0, slash).c_str(), 0755);
  mkdir(dir.c_str(), 0755);
  struct stat st;
  return stat(dir.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

/// The directory part of a path ("." when it has none); trailing slashes are not part of the name.
inline std::string dirName(std::string f) {
  while (f.size() > 1 && f.back() == '/') f.pop_back();
  const size_t slash = f.find_last_of('/');
  return slash == std::string::npos ? "." : f.substr(0, slash);
}

/// The file name part of a path (after the last slash).
inline std::string baseName(const std::string& f) {
  const size_t slash = f.find_last_of('/');
  return slash == std::string::npos ? f : f.substr(slash + 1);
}

/// A default relative to the working directory, else to the source tree.
inline std::string defaultFile(const std::string& rel) {
#ifdef COTTON_ROVER_SOURCE_DIR
  if (!exists(rel) && exists(std::string(COTTON_ROVER_SOURCE_DIR) + "/" + rel))
    return std::string(COTTON_ROVER_SOURCE_DIR) + "/" + rel;
#endif
  return rel;
}

/// `s` as a JSON string literal (quotes and backslashes escaped, control characters blanked).
inline std::string jsonString(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\', o += c;
    else if (c == '\n') o += "\\n";
    else if (static_cast<unsigned char>(c) < 0x20) o += ' ';
    else o += c;
  }
  return o + "\"";
}

/// Milliseconds of wall time since `t0` (tool timing and progress only, never in a core).
inline double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace tools
}  // namespace cotton_rover
