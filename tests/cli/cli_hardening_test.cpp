// The CLI's exit codes and messages on what the mutation fuzzer found (issue
// 12): every reproducer in tests/fuzz_cases exits 0 or 2 with a short message
// naming the file; limits name their flags; a second bake into a locked folder
// exits 2; a bake that runs out of disk leaves a prefix; a signal during
// loading exits 130.
#include <doctest/doctest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <nlohmann/json.hpp>

#include "core/file_util.h"
#include "output/bake_folder.h"
#include "test_support.h"

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

std::string in_quotes(const std::string& s) { return "\"" + s + "\""; }

// Every entry of `dir` but the record of what volskin wrote (.volskin-bake.json,
// which a partial bake keeps too, so that --force removes its frames).
std::vector<std::string> frame_files(const std::string& dir) {
  std::vector<std::string> names;
  if (!fs::is_directory(dir)) return names;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename() != ".volskin-bake.json") names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// Runs the CLI with RLIMIT_FSIZE at `limit` bytes and SIGXFSZ ignored, as on
// a full disk: writes beyond the limit fail with EFBIG. Returns the exit code.
int run_with_file_size_limit(const std::vector<std::string>& args, rlim_t limit) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const rlimit r{limit, limit};
    ::setrlimit(RLIMIT_FSIZE, &r);
    ::signal(SIGXFSZ, SIG_IGN);
    std::vector<char*> argv{const_cast<char*>(VOLSKIN_CLI)};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const int devnull = ::open("/dev/null", O_WRONLY);
    ::dup2(devnull, 1);
    ::dup2(devnull, 2);
    ::execv(VOLSKIN_CLI, argv.data());
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

TEST_CASE("every fuzzer reproducer of the loader and the bake exits 0 or 2 with one short line naming the file") {
  const std::string cases_dir = VOLSKIN_FUZZ_CASES;
  const json cases = json::parse(volskin::read_file(cases_dir + "/cases.json"));
  size_t run = 0;
  for (const json& c : cases) {
    const std::string name = c["name"];
    if (name.rfind("diff_", 0) == 0) continue;  // volskin diff: its own issue
    CAPTURE(name);
    const std::string dir = test::scratch_dir("fuzz_case");
    const std::string input = dir + "/" + c["input"].get<std::string>(), out = dir + "/out";
    const std::string setup = c.value("setup", "");
    if (fs::is_regular_file(cases_dir + "/" + c["input"].get<std::string>()))
      fs::copy_file(cases_dir + "/" + c["input"].get<std::string>(), input);
    if (setup == "dir") fs::create_directories(input);
    if (setup == "fifo") REQUIRE(::mkfifo(input.c_str(), 0600) == 0);
    if (setup.rfind("fifo:", 0) == 0) REQUIRE(::mkfifo((dir + "/" + setup.substr(5)).c_str(), 0600) == 0);
    if (setup.rfind("symlink:", 0) == 0) {
      const std::string rest = setup.substr(8);
      const size_t colon = rest.find(':');
      fs::create_symlink(rest.substr(0, colon), colon == std::string::npos ? input : dir + "/" + rest.substr(colon + 1));
    }
    std::string args;
    for (const json& a : c["args"]) {
      std::string s = a;
      if (s == "{input}") s = input;
      if (s == "{out}") s = out;
      args += in_quotes(s) + " ";
    }
    std::string output;
    const int code = test::run_cli(args, &output);
    CAPTURE(output);
    CHECK((code == 0 || code == 2));
    if (code == 2) {
      // The refusal is one short line naming the file; notes, warnings and
      // the estimate printed before the first frame may come before it.
      std::vector<std::string> errors;
      std::istringstream lines(output);
      for (std::string line; std::getline(lines, line);)
        if (line.rfind("note: ", 0) != 0 && line.rfind("warning: ", 0) != 0 && line.rfind("estimate: ", 0) != 0)
          errors.push_back(line);
      REQUIRE(errors.size() == 1);
      CHECK(errors[0].find(input) != std::string::npos);
      CHECK(errors[0].size() < 400);
      CHECK(output.find("internal error") == std::string::npos);
      for (const std::string& f : frame_files(out)) CHECK(f.rfind("frame_", 0) != 0);
    }
    ++run;
  }
  CHECK(run >= 20);
}

TEST_CASE("CLI: a bake beyond a work limit exits 2 and names the flag that raises it") {
  const std::string elbow = in_quotes(test::testdata("elbow.gltf"));
  const std::pair<const char*, const char*> limits[] = {
      {"--max-frames 30", "--max-frames"},
      {"--max-vertex-frames 1000", "--max-vertex-frames"},
      {"--max-output-bytes 100000", "--max-output-size"},  // the same limit, named by its main flag
  };
  for (const auto& [flag, named] : limits) {
    CAPTURE(flag);
    const std::string dir = test::scratch_path("cli_limit");
    fs::remove_all(dir);
    std::string out;
    CHECK(test::run_cli("bake " + elbow + " -o " + in_quotes(dir) + " " + flag, &out) == 2);
    CHECK(out.find(named) != std::string::npos);
    CHECK(out.find("elbow.gltf") != std::string::npos);
    CHECK_FALSE(fs::exists(dir));
  }
  std::string out;
  CHECK(test::run_cli("bake " + elbow + " -o " + in_quotes(test::scratch_dir("cli_limit_ok")) + " --max-frames 31 -q", &out) == 0);
  CHECK(test::run_cli("bake --help", &out) == 0);
  for (const char* flag : {"--max-frames", "--max-vertex-frames", "--max-output-bytes", "--max-instancing"})
    CHECK(out.find(flag) != std::string::npos);
}

TEST_CASE("CLI: the summary says undefined when no drift is defined") {
  // The bind-only cube with one triangle less: open, so no volume to hold.
  json doc = json::parse(volskin::read_file(test::testdata("features/bind_only.gltf")));
  doc["accessors"][4]["count"] = 33;
  const std::string dir = test::scratch_dir("cli_drift_summary");
  std::ofstream(dir + "/open.gltf") << doc.dump();
  std::string out;
  REQUIRE(test::run_cli("bake " + in_quotes(dir + "/open.gltf") + " --no-close-holes -o " + in_quotes(dir + "/out"), &out) == 0);
  CHECK(out.find("drift undefined (no closed part)") != std::string::npos);
  CHECK(out.find("0 of 1 part corrected (0.0 % of the vertices)") != std::string::npos);
  REQUIRE(test::run_cli("bake " + in_quotes(dir + "/open.gltf") + " -o " + in_quotes(dir + "/capped") + " --correction none", &out) == 0);
  CHECK(out.find("1 of 1 part closed (100.0 % of the vertices)") != std::string::npos);  // capped by default
  REQUIRE(test::run_cli("bake " + in_quotes(test::testdata("features/bind_only.gltf")) + " -o " + in_quotes(dir + "/closed"), &out) == 0);
  CHECK(out.find("undefined") == std::string::npos);
}

TEST_CASE("CLI: a second bake into a folder being written exits 2 naming the other process") {
  const std::string dir = test::scratch_dir("cli_locked");
  const volskin::OutputDirLock other(dir);
  std::string out;
  CHECK(test::run_cli("bake " + in_quotes(test::testdata("elbow.gltf")) + " -o " + in_quotes(dir) + " --force", &out) == 2);
  CHECK(out.find(dir + ": is being written by another volskin (pid " + std::to_string(::getpid()) + ")") !=
        std::string::npos);
}

TEST_CASE("CLI: a bake that cannot write a frame leaves a prefix of complete frames, whatever the threads") {
  // Elbow frames are 177,708 bytes (frame 0), then 191-193 KB: at 193,000 bytes
  // frame 1 fails while frame 2 fits, so a second thread could leave frame 2
  // after the missing 1.
  for (const char* threads : {"1", "2"}) {
    CAPTURE(threads);
    const std::string dir = test::scratch_dir("cli_full_disk");
    const int code = run_with_file_size_limit(
        {"bake", test::testdata("elbow.gltf"), "-o", dir, "--force", "--threads", threads, "-q"}, 193000);
    CHECK(code == 2);
    CHECK(frame_files(dir) == std::vector<std::string>{"frame_0000.obj"});
  }
}

TEST_CASE("CLI: SIGTERM or SIGINT while a large file loads exits 130 and writes nothing") {
  // 30 MB of extras: loading takes a good part of a second, the handler is in
  // place from before main().
  json doc = json::parse(volskin::read_file(test::testdata("features/interp_linear.gltf")));
  doc["extras"] = {{"blob", std::string(30000000, 'A')}};
  const std::string dir = test::scratch_dir("cli_signal_loading");
  std::ofstream(dir + "/big.gltf") << doc.dump();
  for (const std::string command : {"bake", "info"}) {
    for (const std::string sig : {"TERM", "INT"}) {
      CAPTURE(command);
      CAPTURE(sig);
      fs::remove_all(dir + "/out");
      const std::string cmd = in_quotes(VOLSKIN_CLI) + " " + command + " " + in_quotes(dir + "/big.gltf") +
                              (command == "bake" ? " -q -o " + in_quotes(dir + "/out") : std::string()) +
                              " >/dev/null 2>&1 & pid=$!; " + test::kWaitForSignalHandlers + "kill -" + sig +
                              " $pid; wait $pid; echo rc=$?";
      FILE* p = popen(cmd.c_str(), "r");
      REQUIRE(p);
      char buf[64] = {0};
      std::string out;
      while (fgets(buf, sizeof buf, p)) out += buf;
      pclose(p);
      CAPTURE(out);
      if (out.find("rc=0") != std::string::npos) {
        MESSAGE("loading finished before the signal arrived; nothing to check");
        continue;
      }
      CHECK(out.find("rc=130") != std::string::npos);
      CHECK(frame_files(dir + "/out").empty());
    }
  }
}
