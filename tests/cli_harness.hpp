// Test support for the end-to-end tests that run the real `cellmatrix` binary (built beside
// the tests, CELLMATRIX_BINARY_DIR "/cellmatrix") in a child process: per-test folders that
// are removed when every test passed, spawning with captured stdout/stderr and an optional
// environment, and small readers for the files a run writes. Header-only; include it from
// one source file per test binary (it registers a gtest environment).
#pragma once

#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern char** environ;

namespace cellmatrix::cli_harness {

namespace fs = std::filesystem;

inline const std::string kBinary = CELLMATRIX_BINARY_DIR "/cellmatrix";

inline std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in) << "cannot read " << path;
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void write_file(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  EXPECT_TRUE(out) << "cannot write " << path;
}

// Lines without their "\n"; a table always ends with one, so there is no empty last line.
inline std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = text.find('\n', start);
    lines.push_back(text.substr(start, end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return lines;
}

// Comma-separated fields; a trailing comma gives a last empty field.
inline std::vector<std::string> fields_of(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(line.substr(start, comma - start));
    if (comma == std::string::npos) return fields;
    start = comma + 1;
  }
}

// Temporary files that an interrupted or unfinished write leaves behind.
inline std::vector<std::string> leftover_temp_files(const fs::path& dir) {
  std::vector<std::string> left;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.ends_with(".partial") || name.find(".tmp.") != std::string::npos) {
      left.push_back(entry.path().string());
    }
  }
  return left;
}

// The folder of this test process under ::testing::TempDir(), named after the test binary;
// removed at the end unless a test failed (then it is kept for inspection).
inline fs::path process_dir() {
  return fs::path(::testing::TempDir()) /
         (std::string("cellmatrix_") + program_invocation_short_name + "_" +
          std::to_string(::getpid()));
}

class TempDirCleanup : public ::testing::Environment {
 public:
  void TearDown() override {
    if (::testing::UnitTest::GetInstance()->Passed()) {
      std::error_code ignored;
      fs::remove_all(process_dir(), ignored);
    }
  }
};

[[maybe_unused]] inline ::testing::Environment* const kCleanup =
    ::testing::AddGlobalTestEnvironment(new TempDirCleanup);

// A fresh, empty folder for the current test.
inline fs::path test_dir() {
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  fs::path dir = process_dir() / (std::string(info->test_suite_name()) + "." + info->name());
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

struct Result {
  int status = -1;  // exit status; -1 if the process did not exit normally
  std::string out;
  std::string err;
};

// The environment of this process with `extra` ("NAME=value") set, replacing any value of
// the same name (getenv would find the first one).
inline std::vector<std::string> environment_with(const std::vector<std::string>& extra) {
  auto name_of = [](const std::string& entry) { return entry.substr(0, entry.find('=')); };
  std::vector<std::string> env = extra;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string entry(*e);
    const bool replaced = std::any_of(extra.begin(), extra.end(), [&](const std::string& x) {
      return name_of(x) == name_of(entry);
    });
    if (!replaced) env.push_back(entry);
  }
  return env;
}

inline std::vector<char*> pointers(std::vector<std::string>& texts) {
  std::vector<char*> p;
  for (std::string& t : texts) p.push_back(t.data());
  p.push_back(nullptr);
  return p;
}

// Starts `argv` (argv[0]: the program path) with stdin from /dev/null and stdout/stderr into
// DIR/TAG.out and DIR/TAG.err; -1 if it cannot be started.
inline pid_t start(std::vector<std::string> argv, const fs::path& dir, const std::string& tag,
                   const std::vector<std::string>& extra_env = {}) {
  std::vector<std::string> env = environment_with(extra_env);
  std::vector<char*> argv_p = pointers(argv);
  std::vector<char*> env_p = pointers(env);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, (dir / (tag + ".out")).c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, (dir / (tag + ".err")).c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  const int spawned =
      posix_spawn(&pid, argv[0].c_str(), &actions, nullptr, argv_p.data(), env_p.data());
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) {
    ADD_FAILURE() << "cannot start " << argv[0] << ": " << std::strerror(spawned);
    return -1;
  }
  return pid;
}

// The exit status of `pid`, -1 if it did not exit normally.
inline int wait_for(pid_t pid) {
  int wait_status = 0;
  while (::waitpid(pid, &wait_status, 0) < 0) {
    if (errno != EINTR) {
      ADD_FAILURE() << "waitpid: " << std::strerror(errno);
      return -1;
    }
  }
  return WIFEXITED(wait_status) ? WEXITSTATUS(wait_status) : -1;
}

// Runs `argv` to its end with its output captured in files under `dir`.
inline Result run_program(const std::vector<std::string>& argv, const fs::path& dir,
                          const std::vector<std::string>& extra_env = {}) {
  static int counter = 0;
  const std::string tag = "cmd" + std::to_string(counter++);
  Result result;
  const pid_t pid = start(argv, dir, tag, extra_env);
  if (pid < 0) return result;
  result.status = wait_for(pid);
  result.out = read_file(dir / (tag + ".out"));
  result.err = read_file(dir / (tag + ".err"));
  return result;
}

// Runs `cellmatrix ARGS...`.
inline Result run_cli(std::vector<std::string> args, const fs::path& dir,
                      const std::vector<std::string>& extra_env = {}) {
  args.insert(args.begin(), kBinary);
  return run_program(args, dir, extra_env);
}

// The command line and what it printed, for a failure message.
inline std::string describe(const std::vector<std::string>& args, const Result& r) {
  std::string text = "cellmatrix";
  for (const std::string& a : args) text += " " + a;
  return text + "\n  status " + std::to_string(r.status) + "\n  stdout: " + r.out +
         "\n  stderr: " + r.err;
}

}  // namespace cellmatrix::cli_harness
