// `shoal run` interrupted by SIGINT / SIGTERM at many moments (the real program, as a child
// process): whenever the signal arrives, the exit code says so (130 / 143, or 0 if the run had
// already finished), everything recorded up to then is on disk, RUN_INCOMPLETE and
// summary.json tell the truth, and no temporary file is left behind.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::string Slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path FreshDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A small 2D scene of two devices and a moving obstacle, `duration` long, with `extra`.
std::string Scene(double duration, double dt, const std::string& extra = "") {
  std::ostringstream s;
  s << "[simulation]\nduration = " << duration << "\ndt = " << dt << "\n\n"
    << R"([tank]
size = [0.4, 0.2, 0.1]

[field]
dimension = 2
cell_size = 0.01

[[obstacle]]
name = "ball"
shape = { kind = "sphere", radius = 0.015 }
position = [0.04, 0.04, 0.0]
motion = { kind = "circle", center = [0.0, 0.04, 0.0], radius = 0.04, period = 2.0 }

[[device]]
name = "D1"
position = [-0.06, -0.04, 0.0]
emitter = { plus = [0.03, 0.01, 0.0], minus = [-0.03, 0.01, 0.0] }
receiver = { plus = [0.03, -0.01, 0.0], minus = [-0.03, -0.01, 0.0] }

[[device]]
name = "D2"
position = [0.06, -0.04, 0.0]
emitter = { plus = [0.03, 0.01, 0.0], minus = [-0.03, 0.01, 0.0] }
receiver = { plus = [0.03, -0.01, 0.0], minus = [-0.03, -0.01, 0.0] }
clock = { start_phase = 0.4 }
)" << extra;
  return s.str();
}

struct Outcome {
  int exit_code = -1;
  fs::path out;
};

// Runs `shoal run scene -o dir/out`, sends `sig` after `delay` seconds, waits.
Outcome RunAndSignal(const fs::path& dir, const std::string& scene_text, double delay, int sig) {
  const fs::path scene = dir / "scene.toml";
  std::ofstream(scene) << scene_text;
  Outcome o;
  o.out = dir / "out";
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 2);
    ::execl(SHOAL_BINARY, SHOAL_BINARY, "run", scene.c_str(), "-o", o.out.c_str(), "-q",
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  std::this_thread::sleep_for(std::chrono::duration<double>(delay));
  ::kill(pid, sig);
  int status = 0;
  ::waitpid(pid, &status, 0);
  o.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return o;
}

// The time of the last traces.csv row.
double LastTraceTime(const fs::path& out) {
  std::istringstream in(Slurp(out / "traces.csv"));
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  if (last.rfind("time,", 0) == 0) return -1;
  return std::stod(last.substr(0, last.find(',')));
}

// No ".NAME.tmp.*" file anywhere under `out`.
void ExpectNoTemporaries(const fs::path& out) {
  for (const auto& e : fs::recursive_directory_iterator(out)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
  }
}

// What the folder says must match the exit code.
void ExpectHonest(const Outcome& o, int interrupted_code) {
  ASSERT_TRUE(o.exit_code == interrupted_code || o.exit_code == 0) << "exit " << o.exit_code;
  const std::string summary = Slurp(o.out / "summary.json");
  if (o.exit_code == 0) {
    EXPECT_FALSE(fs::exists(o.out / "RUN_INCOMPLETE"));
    EXPECT_THAT(summary, HasSubstr("\"status\": \"complete\""));
  } else {
    EXPECT_TRUE(fs::exists(o.out / "RUN_INCOMPLETE"));
    EXPECT_THAT(summary, HasSubstr("\"status\": \"incomplete\""));
    EXPECT_THAT(summary, HasSubstr("\"end\": \"interrupted\""));
  }
  EXPECT_TRUE(fs::exists(o.out / "traces.csv"));
  EXPECT_TRUE(fs::exists(o.out / "couplings.csv"));
  ExpectNoTemporaries(o.out);
}

TEST(RunSignals, SigintMidRunKeepsTicksUpToTheTimeReached) {
  const fs::path dir = FreshDir("shoal_sigint_mid");
  const Outcome o = RunAndSignal(dir, Scene(600.0, 0.01), 1.5, SIGINT);
  EXPECT_EQ(o.exit_code, 130);
  ExpectHonest(o, 130);
  // summary.json's simulated_time is where the devices were brought; the last tick is within
  // one clock period (2 ms) of it.
  const std::string summary = Slurp(o.out / "summary.json");
  const size_t at = summary.find("\"simulated_time\": ");
  ASSERT_NE(at, std::string::npos);
  const double reached = std::stod(summary.substr(at + 18));
  EXPECT_GT(reached, 0.0);
  EXPECT_NEAR(LastTraceTime(o.out), reached, 0.002 + 1e-9);
}

TEST(RunSignals, SigtermExitsWith143) {
  const fs::path dir = FreshDir("shoal_sigterm_mid");
  const Outcome o = RunAndSignal(dir, Scene(600.0, 0.01), 1.0, SIGTERM);
  EXPECT_EQ(o.exit_code, 143);
  ExpectHonest(o, 143);
}

TEST(RunSignals, TinyTimeStepStaticSceneKeepsItsRows) {
  // Many physics steps between field solves: the rows are on disk as they are made.
  const fs::path dir = FreshDir("shoal_sigint_tiny_dt");
  std::string text = Scene(100.0, 1e-5);
  text.replace(text.find("motion = {"), text.find('\n', text.find("motion = {")) - text.find("motion = {"), "");
  const Outcome o = RunAndSignal(dir, text, 1.5, SIGINT);
  EXPECT_EQ(o.exit_code, 130);
  ExpectHonest(o, 130);
  EXPECT_GT(LastTraceTime(o.out), 0.0);
}

TEST(RunSignals, SignalAtAnyMomentGivesAnHonestFolder) {
  // A short run with many pictures: the signal lands before, during and after the
  // simulation, while the data are written and while the maps are drawn.
  std::string maps = "\n[[output.field_map]]\ntimes = [";
  for (int k = 0; k <= 5; ++k) maps += (k ? ", " : "") + std::to_string(k * 0.1);
  maps += "]\nwidth = 1600\n";
  const std::string text = Scene(0.5, 0.01, maps);
  for (double delay : {0.05, 1.0, 2.5, 4.0, 6.0, 9.0}) {
    SCOPED_TRACE("delay " + std::to_string(delay));
    const fs::path dir = FreshDir("shoal_sigint_any");
    const Outcome o = RunAndSignal(dir, text, delay, SIGINT);
    if (!fs::exists(o.out / "summary.json")) {
      // Only possible if the signal arrived before the folder was created.
      EXPECT_EQ(o.exit_code, 130);
      continue;
    }
    ExpectHonest(o, 130);
  }
}

}  // namespace
