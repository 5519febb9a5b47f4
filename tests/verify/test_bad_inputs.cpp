// The bad-input corpus (tests/bad_inputs/, manifest cases.json, made by make_corpus.py): every
// case runs the `clearstep` binary directly (posix_spawn, no shell) and must end with the
// expected exit code (2 for bad input), not by a signal, within the hang guard, with output that
// names the file, the element or field and the value, and without touching a requested output
// file (pre-filled with a sentinel) or leaving a temporary file beside it.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace clearstep {
namespace {

namespace fs = std::filesystem;

struct BadInputCase {
  std::string name;
  std::vector<std::string> args;
  int exit_code = 2;
  std::vector<std::string> expect;
  std::string output;  ///< file name in {out} pre-filled with a sentinel, or empty
};

fs::path corpusDir() {
  return fs::canonical(fs::path(CLEARSTEP_SOURCE_DIR) / "tests" / "bad_inputs");
}

std::vector<BadInputCase> loadCases() {
  std::ifstream in(corpusDir() / "cases.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  std::vector<BadInputCase> out;
  for (const nlohmann::json& c : j.at("cases")) {
    BadInputCase b;
    b.name = c.at("name").get<std::string>();
    b.args = c.at("args").get<std::vector<std::string>>();
    b.exit_code = c.at("exit").get<int>();
    b.expect = c.at("expect").get<std::vector<std::string>>();
    if (c.contains("output")) b.output = c.at("output").get<std::string>();
    out.push_back(std::move(b));
  }
  return out;
}

std::string expand(std::string s, const fs::path& out_dir) {
  const std::pair<std::string, std::string> subs[] = {
      {"{corpus}", corpusDir().string()},
      {"{hrp2}", (fs::path(CLEARSTEP_MESHES_DIR) / "hrp2").string()},
      {"{out}", out_dir.string()}};
  for (const auto& [key, value] : subs)
    for (std::size_t at = s.find(key); at != std::string::npos; at = s.find(key, at + value.size()))
      s.replace(at, key.size(), value);
  return s;
}

std::string readAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/** Seconds a case may run before it is taken for a hang and killed (not a speed assertion:
 *  sanitizer builds raise it with CLEARSTEP_HANG_GUARD_S). */
double hangGuardSeconds() {
  if (const char* env = std::getenv("CLEARSTEP_HANG_GUARD_S"); env && *env) return std::atof(env);
  return 20.0;
}

struct RunResult {
  bool exited = false;
  int exit_code = -1;
  int signal = 0;
  bool timed_out = false;
  std::string out, err;
};

RunResult run(const std::vector<std::string>& args, const fs::path& scratch) {
  const std::string binary = std::string(CLEARSTEP_BINARY_DIR) + "/verify/cli/clearstep";
  std::vector<std::string> argv_s{binary};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);

  const std::string out_path = (scratch / "stdout.txt").string();
  const std::string err_path = (scratch / "stderr.txt").string();
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_addopen(&actions, 2, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, binary.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  RunResult r;
  if (rc != 0) {
    r.err = "posix_spawn failed: " + std::string(std::strerror(rc));
    return r;
  }
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(hangGuardSeconds());
  int status = 0;
  while (true) {
    const pid_t done = waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (std::chrono::steady_clock::now() > deadline) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      r.timed_out = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  r.exited = WIFEXITED(status);
  if (r.exited) r.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  r.out = readAll(out_path);
  r.err = readAll(err_path);
  return r;
}

class BadInput : public ::testing::TestWithParam<BadInputCase> {};

constexpr const char* kSentinel = "sentinel: clearstep must not touch this file\n";

TEST_P(BadInput, ExitCodeMessageAndOutputsIntact) {
  const BadInputCase& c = GetParam();
  const fs::path scratch = fs::temp_directory_path() /
                           ("clearstep-bad-input-" + c.name + "-" + std::to_string(getpid()));
  fs::remove_all(scratch);
  const fs::path out_dir = scratch / "out";
  fs::create_directories(out_dir);
  if (!c.output.empty()) std::ofstream(out_dir / c.output) << kSentinel;

  std::vector<std::string> args;
  for (const std::string& a : c.args) args.push_back(expand(a, out_dir));
  const RunResult r = run(args, scratch);
  std::string command = "clearstep";
  for (const std::string& a : args) command += " " + a;
  SCOPED_TRACE(command + "\n--- stdout:\n" + r.out + "--- stderr:\n" + r.err);

  EXPECT_FALSE(r.timed_out) << "killed after the " << hangGuardSeconds() << " s hang guard";
  EXPECT_EQ(r.signal, 0) << "killed by signal " << r.signal;
  ASSERT_TRUE(r.exited);
  EXPECT_EQ(r.exit_code, c.exit_code);
  const std::string all = r.err + r.out;
  for (const std::string& e : c.expect) {
    const std::string want = expand(e, out_dir);
    EXPECT_NE(all.find(want), std::string::npos) << "missing in the output: " << want;
  }
  if (c.exit_code == 2) {
    EXPECT_EQ(r.err.rfind("clearstep: error: ", 0), 0u) << "an input error starts so";
    EXPECT_EQ(r.err.find("internal error"), std::string::npos);
  }
  // Nothing written into the output directory except what was there.
  std::set<std::string> files;
  for (const auto& entry : fs::directory_iterator(out_dir))
    files.insert(entry.path().filename().string());
  const std::set<std::string> expected_files =
      c.output.empty() ? std::set<std::string>{} : std::set<std::string>{c.output};
  EXPECT_EQ(files, expected_files) << "a file was created (or removed) in the output directory";
  if (!c.output.empty()) {
    EXPECT_EQ(readAll(out_dir / c.output), kSentinel);
  }
  fs::remove_all(scratch);
}

std::string caseName(const ::testing::TestParamInfo<BadInputCase>& info) {
  std::string n = info.param.name;
  for (char& ch : n)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return n;
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadInput, ::testing::ValuesIn(loadCases()), caseName);

TEST(BadInputCorpus, CoversTheIssueListAndEveryFileExists) {
  const std::vector<BadInputCase> cases = loadCases();
  std::size_t rejected = 0;
  std::set<std::string> names, prefixes;
  for (const BadInputCase& c : cases) {
    EXPECT_TRUE(names.insert(c.name).second) << "duplicate case " << c.name;
    prefixes.insert(c.name.substr(0, c.name.find('_')));
    rejected += c.exit_code == 2;
    for (const std::string& a : c.args) {
      if (a.rfind("{corpus}/", 0) == 0 && a.find("does_not_exist") == std::string::npos) {
        EXPECT_TRUE(fs::exists(fs::symlink_status(expand(a, "/nonexistent"))))
            << c.name << ": " << a;
      }
    }
  }
  EXPECT_GE(rejected, 40u);
  EXPECT_EQ(prefixes, (std::set<std::string>{"csv", "feasibility", "obstacle", "plan", "urdf"}));
  // The committed symlink that points out of the model root is still a symlink.
  EXPECT_TRUE(fs::is_symlink(corpusDir() / "urdf" / "meshes" / "link_out.stl"));
}

TEST(Security, NoShellIsEverInvoked) {
  // No library or command-line source starts a shell or another program (system, popen, exec*,
  // posix_spawn): file names from inputs can never reach a command line.
  const fs::path root = CLEARSTEP_SOURCE_DIR;
  std::size_t files = 0;
  for (const char* dir :
       {"geometry/src", "geometry/include", "planner/src", "planner/include", "verify/src",
        "verify/include", "verify/cli", "reports/src", "reports/include"})
    for (const auto& entry : fs::recursive_directory_iterator(root / dir)) {
      const std::string ext = entry.path().extension().string();
      if (ext != ".cpp" && ext != ".h") continue;
      ++files;
      const std::string text = readAll(entry.path());
      for (const char* call : {"system(", "popen(", "execv", "execl", "posix_spawn", "fork("})
        EXPECT_EQ(text.find(call), std::string::npos) << entry.path() << " contains " << call;
    }
  EXPECT_GT(files, 50u);
}

}  // namespace
}  // namespace clearstep
