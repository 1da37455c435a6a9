#pragma once
// Running the real seatbench binary (SEATBENCH_CLI) from a test, and scratch files.
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace seatbench::testing {

struct CliResult {
  int exit_code;
  std::string output;  // stdout and stderr
};

// runs `seatbench ARGS` (with the environment assignments `env`, "NAME=value ..."); killed
// after `limit_s` seconds (exit code 137), so that a command that would hang fails its test
// instead of holding the suite
inline CliResult RunCli(const std::string& args, int limit_s = 600, const std::string& env = "") {
  const std::string cmd = (env.empty() ? "" : "env " + env + " ") + "timeout -s KILL " + std::to_string(limit_s) +
                          " " + std::string(SEATBENCH_CLI) + " " + args + " 2>&1";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  REQUIRE(pipe != nullptr);
  std::string out;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, pipe) != nullptr) out += buf;
  const int status = ::pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

// a fresh scratch folder per test and process (another build's CTest may run the same test
// at the same time)
inline std::filesystem::path Scratch(const std::string& name) {
  std::filesystem::path dir = std::filesystem::temp_directory_path() /
                              ("seatbench_cli_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::string WriteFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  return path.string();
}

// a file's bytes ("" when it cannot be read)
inline std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

}  // namespace seatbench::testing
