#pragma once
// Running the real `vbi` executable from a test: a temporary folder, and one process
// with extra environment variables, its stdout and stderr captured (no shell).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "temp_dir.h"

extern char** environ;

namespace vbi::test {

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Process {
  int exit_code = -1;  ///< the exit status; -1 if the process did not exit normally
  std::string out;     ///< stdout
  std::string err;     ///< stderr
};

/// Runs `exe` (a path, or a name looked up on PATH) with `args`; `env` ("NAME=value") is
/// added to this process's environment. Captures stdout and stderr.
inline Process run_program(const std::string& exe, const std::vector<std::string>& args,
                           const std::vector<std::string>& env = {}) {
  TempDir capture;
  const std::string out_file = (capture.path() / "stdout").string();
  const std::string err_file = (capture.path() / "stderr").string();
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_addopen(&actions, 2, err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  std::vector<std::string> argv_s{exe};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_s(env);
  for (char** e = environ; *e != nullptr; ++e) env_s.emplace_back(*e);
  std::vector<char*> envp;
  for (auto& e : env_s) envp.push_back(e.data());
  envp.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, exe.c_str(), &actions, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  Process r;
  if (rc != 0) {
    ADD_FAILURE() << "posix_spawnp(" << exe << ") failed: " << rc;
    return r;
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
  }
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  r.out = slurp(out_file);
  r.err = slurp(err_file);
  return r;
}

/// Runs VBI_EXE with `args`; `env` ("NAME=value") is added to this process's environment.
inline Process run_vbi(const std::vector<std::string>& args,
                       const std::vector<std::string>& env = {}) {
  return run_program(VBI_EXE, args, env);
}

}  // namespace vbi::test
