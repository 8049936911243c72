// End-to-end tests of the `utm` program: runs the real binary (UTM_BINARY) on the stock
// scenarios and on broken files, and checks exit codes, JSON, FCD determinism and that SUMO's
// own traceExporter.py reads the FCD.
#include <google/protobuf/text_format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "policy/checkpoint.h"
#include "scenarios/loader.h"

#ifndef UTM_BINARY
#error "UTM_BINARY (path of the utm executable) must be defined by the build"
#endif

namespace {

namespace fs = std::filesystem;

struct Result {
  int exit_code = -1;
  std::string out;
  std::string err;
};

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') {
      q += "'\\''";
    } else {
      q += c;
    }
  }
  return q + "'";
}

std::string stock(const std::string& name) {
  return std::string(UTM_SOURCE_DIR) + "/scenarios/stock/" + name + ".pbtxt";
}

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ =
        fs::temp_directory_path() / ("utm_cli_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path path(const std::string& name) const { return dir_ / name; }

  // Runs `utm ARGS` with stdout and stderr captured in files of the test directory.
  Result utm(const std::string& args) const {
    const fs::path out = path("stdout.txt"), err = path("stderr.txt");
    const std::string cmd = quote(UTM_BINARY) + " " + args + " >" + quote(out.string()) + " 2>" +
                            quote(err.string()) + " </dev/null";
    const int status = std::system(cmd.c_str());
    Result r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = readFile(out);
    r.err = readFile(err);
    return r;
  }

  // A scenario file in the test directory.
  fs::path writeScenario(const std::string& name, const std::string& text) const {
    const fs::path p = path(name);
    std::ofstream(p) << text;
    return p;
  }

  fs::path dir_;
};

const char* kGoodScenario = R"txt(name: "mini"
airspace { min { x: -10 y: -10 z: 0 } max { x: 30 y: 30 z: 20 } }
agent { id: "hero" role: HERO start { x: 0 y: 0 z: 0 } goal { x: 20.3 y: 20.3 z: 0 } }
)txt";

// kGoodScenario followed by a two-line `simulation` block whose second line, `  dt_s: -0.1`,
// is the bad value: its 1-based line number.
const char* kBadDt = "simulation {\n  dt_s: -0.1\n}\n";
int badDtLine() {
  const std::string good = kGoodScenario;
  return static_cast<int>(std::count(good.begin(), good.end(), '\n')) + 2;
}

TEST_F(CliTest, EveryStockScenarioRuns) {
  for (const char* name : {"phase1", "phase2", "scenario1", "scenario2", "buildings"}) {
    const fs::path fcd = path(std::string(name) + ".xml");
    const Result r = utm("run " + quote(stock(name)) + " --fcd-output " + quote(fcd.string()));
    EXPECT_EQ(r.exit_code, 0) << name << "\n" << r.err;
    EXPECT_NE(r.out.find("goal"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("collision"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("timeout"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("min separation"), std::string::npos) << r.out;
    EXPECT_GT(fs::file_size(fcd), 1000u) << name;
  }
}

TEST_F(CliTest, ValidateAcceptsTheStockScenarios) {
  std::string files;
  for (const char* name : {"phase1", "phase2", "scenario1", "scenario2", "buildings"}) {
    files += " " + quote(stock(name));
  }
  const Result r = utm("validate" + files);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("phase1.pbtxt: ok"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("buildings.pbtxt: ok"), std::string::npos) << r.out;
}

TEST_F(CliTest, JsonSummary) {
  Result r = utm("run " + quote(stock("phase1")) + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);  // throws on invalid JSON
  for (const char* key :
       {"episodes", "goal_rate", "collision_rate", "timeout_rate", "min_separation_m"}) {
    EXPECT_TRUE(j.contains(key)) << key << "\n" << r.out;
  }
  EXPECT_EQ(j["episodes"].get<int>(), 1);
  EXPECT_DOUBLE_EQ(j["goal_rate"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["collision_rate"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(j["timeout_rate"].get<double>(), 0.0);
  // Phase 1 has no adversary: the minimum separation is the Friend's 3 m offset (give or take
  // the start jitter).
  EXPECT_NEAR(j["min_separation_m"].get<double>(), 3.0, 1.0);

  r = utm("run " + quote(stock("phase2")) + " --json --episodes 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json k = nlohmann::json::parse(r.out);
  EXPECT_EQ(k["episodes"].get<int>(), 2);
  EXPECT_DOUBLE_EQ(k["collision_rate"].get<double>(), 1.0) << "the undefended Hero is hit";
  EXPECT_DOUBLE_EQ(k["goal_rate"].get<double>() + k["collision_rate"].get<double>() +
                       k["timeout_rate"].get<double>(),
                   1.0);
  EXPECT_LT(k["min_separation_m"].get<double>(), 1.5);
}

TEST_F(CliTest, SameSeedGivesByteIdenticalOutputsAnotherSeedDiffers) {
  auto runWith = [&](int seed, const std::string& tag) {
    const fs::path fcd = path(tag + ".xml"), json = path(tag + ".json");
    const Result r =
        utm("run " + quote(stock("scenario1")) + " --episodes 3 --seed " + std::to_string(seed) +
            " --fcd-output " + quote(fcd.string()) + " --summary-json " + quote(json.string()));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return std::make_pair(readFile(fcd), readFile(json));
  };
  const auto a = runWith(11, "a");
  const auto b = runWith(11, "b");
  const auto c = runWith(12, "c");
  ASSERT_FALSE(a.first.empty());
  ASSERT_FALSE(a.second.empty());
  EXPECT_EQ(a.first, b.first) << "FCD differs for the same seed";
  EXPECT_EQ(a.second, b.second) << "JSON differs for the same seed";
  EXPECT_NE(a.first, c.first) << "FCD identical for another seed";
  // Three episodes, vehicle ids suffixed per episode.
  EXPECT_NE(a.first.find("id=\"hero_e2\""), std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(a.second)["episodes"].get<int>(), 3);
}

// FCD with the vehicle records of every timestep sorted (by their text, i.e. by id first).
std::string fcdSortedById(const std::string& fcd) {
  std::istringstream in(fcd);
  std::string line, out;
  std::vector<std::string> vehicles;
  while (std::getline(in, line)) {
    if (line.find("<vehicle ") != std::string::npos) {
      vehicles.push_back(line);
      continue;
    }
    std::sort(vehicles.begin(), vehicles.end());
    for (const std::string& v : vehicles) out += v + "\n";
    vehicles.clear();
    out += line + "\n";
  }
  return out;
}

TEST_F(CliTest, PermutingTheAgentsOfAScenarioFileChangesNoOutput) {
  // Scenario 1 with its shipped policies, GPS noise and start jitter, as written and with the
  // agents in reverse order (checkpoint paths made absolute for the copies).
  utm::scenario::Scenario s = utm::scenario::loadScenario(stock("scenario1"));
  const fs::path stock_dir = fs::path(stock("scenario1")).parent_path();
  for (utm::scenario::Agent& a : *s.mutable_agent()) {
    if (a.controller().has_policy()) {
      auto* p = a.mutable_controller()->mutable_policy();
      p->set_checkpoint(fs::weakly_canonical(stock_dir / p->checkpoint()).string());
    }
  }
  ASSERT_GE(s.agent_size(), 3);
  std::string as_written, reversed;
  google::protobuf::TextFormat::PrintToString(s, &as_written);
  std::reverse(s.mutable_agent()->begin(), s.mutable_agent()->end());
  google::protobuf::TextFormat::PrintToString(s, &reversed);
  ASSERT_NE(as_written, reversed);
  auto runOn = [&](const std::string& tag, const std::string& text) {
    const fs::path file = writeScenario(tag + ".pbtxt", text);
    const fs::path fcd = path(tag + ".xml"), json = path(tag + ".json");
    const Result r = utm("run " + quote(file.string()) + " --episodes 20 --fcd-output " +
                         quote(fcd.string()) + " --summary-json " + quote(json.string()));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    nlohmann::json summary = nlohmann::json::parse(readFile(json));
    summary.erase("scenario");
    return std::make_pair(fcdSortedById(readFile(fcd)), summary.dump());
  };
  const auto a = runOn("as_written", as_written);
  const auto b = runOn("reversed", reversed);
  ASSERT_GT(a.first.size(), 1000u);
  EXPECT_EQ(a.first, b.first) << "FCD records differ when the agents are permuted";
  EXPECT_EQ(a.second, b.second) << "summary differs when the agents are permuted";
}

TEST_F(CliTest, ValidateReportsTheLocationOfABadValue) {
  // Line 3, the negative dt.
  const fs::path bad = writeScenario("bad_dt.pbtxt", std::string(kGoodScenario) + kBadDt);
  const Result r = utm("validate " + quote(bad.string()));
  EXPECT_EQ(r.exit_code, 2);
  const std::regex located(
      std::regex_replace(bad.string(), std::regex(R"([.^$|()\[\]{}*+?\\])"), R"(\$&)") +
      R"(:(\d+):(\d+): error: .*dt)");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.err, m, located)) << r.err;
  EXPECT_EQ(m[1].str(), std::to_string(badDtLine())) << r.err;
  EXPECT_EQ(m[2].str(), "3") << r.err;  // the column of `dt_s`
  EXPECT_EQ(r.out.find("ok"), std::string::npos);
}

TEST_F(CliTest, ValidateReportsTheLocationOfASyntaxError) {
  const fs::path bad = writeScenario("bad_syntax.pbtxt", "name: \"x\"\nairspace { min { x: 1 }\n");
  const Result r = utm("validate " + quote(bad.string()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(std::regex_search(r.err, std::regex("bad_syntax\\.pbtxt:\\d+:\\d+: error: ")))
      << r.err;
}

TEST_F(CliTest, ValidateAStockBadFileFromTheTestData) {
  const std::string bad = std::string(UTM_TEST_DATA) + "/scenarios/bad/negative_dt.pbtxt";
  ASSERT_TRUE(fs::exists(bad));
  const Result r = utm("validate " + quote(bad));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(std::regex_search(r.err, std::regex("negative_dt\\.pbtxt:\\d+:\\d+: error: ")))
      << r.err;
}

TEST_F(CliTest, RunOnABadFileExitsTwoAndWritesNothing) {
  const fs::path bad = writeScenario("bad_run.pbtxt", std::string(kGoodScenario) + kBadDt);
  const fs::path fcd = path("never.xml"), json = path("never.json");
  const Result r = utm("run " + quote(bad.string()) + " --fcd-output " + quote(fcd.string()) +
                       " --summary-json " + quote(json.string()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(fs::exists(fcd));
  EXPECT_FALSE(fs::exists(json));
  EXPECT_NE(r.err.find("bad_run.pbtxt:" + std::to_string(badDtLine()) + ":3: error:"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST_F(CliTest, RunRefusesMoreEpisodesThanItsWorkBound) {
  const fs::path good = writeScenario("good.pbtxt", kGoodScenario);
  // 1 drone x 200 steps (the default step limit) x 1e7 episodes = 2e9 drone-steps.
  const Result r = utm("run " + quote(good.string()) + " --episodes 10000000");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--episodes = 10000000"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("drone-steps, more than the limit of 1e+09"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST_F(CliTest, SweepRefusesADensityOverTheFlightBoundBeforeAnyRun) {
  const std::string corridor =
      std::string(UTM_SOURCE_DIR) + "/scenarios/corridors/corridor_tube.pbtxt";
  const Result r = utm("sweep " + quote(corridor) + " --densities 10,100001 --out " +
                       quote(path("out").string()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("density 100001 flights: more than 100000 flights"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(path("out/sweep.json")));
}

TEST_F(CliTest, JsonOutputsEscapeAPathThatIsNotUtf8) {
  // The Hero's checkpoint under a name with a 0xFF byte: the robust protocol's JSON names it.
  const fs::path hero = path("hero\xff.ckpt");
  fs::copy_file(fs::path(UTM_SOURCE_DIR) / "policy/hero_robust.ckpt", hero);
  const Result r = utm("evaluate --protocol robust --hero " + quote(hero.string()) +
                       " --encounters 2 --no-sampled --no-reference --json");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);  // valid UTF-8 JSON
  EXPECT_NE(j.dump().find("hero\xef\xbf\xbd.ckpt"), std::string::npos) << r.out;  // U+FFFD
}

TEST_F(CliTest, TrainDistillRejectsBadSettingsAndWritesNothing) {
  for (const char* args : {"--distill --distill-iterations 0", "--distill --distill-episodes 0",
                           "--distill --distill-iterations 1 --distill-blame-window 0",
                           "--distill --robust --distill-iterations 1"}) {
    const Result r = utm(std::string("train ") + args + " --policy-dir " + quote(dir_.string()));
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_FALSE(r.err.empty()) << args;
  }
  EXPECT_FALSE(fs::exists(path("hero_robust.ckpt")));
  EXPECT_FALSE(fs::exists(path("robust")));
}

TEST_F(CliTest, RunOnAMissingFileExitsTwo) {
  const fs::path fcd = path("never.xml");
  const Result r =
      utm("run " + quote(path("missing.pbtxt").string()) + " --fcd-output " + quote(fcd.string()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(fs::exists(fcd));
  EXPECT_NE(r.err.find("missing.pbtxt"), std::string::npos) << r.err;
}

TEST_F(CliTest, GoodMinimalScenarioRunsAndValidates) {
  const fs::path good = writeScenario("mini.pbtxt", kGoodScenario);
  EXPECT_EQ(utm("validate " + quote(good.string())).exit_code, 0);
  const Result r = utm("run " + quote(good.string()) + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_DOUBLE_EQ(j["goal_rate"].get<double>(), 1.0);
  EXPECT_TRUE(j["min_separation_m"].is_null()) << "no other drone: no separation";
}

// SUMO's own tools read the FCD: traceExporter.py converts it to an IPG trace (one line per
// vehicle and timestep: time x y z angle ...) without needing a road network.
std::string shipped(const std::string& relative) {
  return std::string(UTM_SOURCE_DIR) + "/scenarios/" + relative;
}

const char* kCorridor01 = "regression/corridor_01_f4.corridor.pbtxt";

// `utm validate` decides every file's kind from its content and builds it as the command that
// runs it would: every shipped scenario file of every kind passes.
TEST_F(CliTest, ValidateChecksEveryShippedKind) {
  std::string files;
  int n = 0;
  for (const char* folder : {"stock", "regression", "corridors", "cosim"}) {
    for (const auto& entry : fs::directory_iterator(shipped(folder))) {
      if (entry.path().extension() != ".pbtxt") continue;
#ifndef UTM_HAVE_COSIM
      if (entry.path().string().find(".cosim.") != std::string::npos) continue;
#endif
      files += " " + quote(entry.path().string());
      ++n;
    }
  }
  ASSERT_GE(n, 30);
  const Result r = utm("validate" + files);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), n) << r.out;
  EXPECT_NE(r.out.find("phase2.pbtxt: ok (three-agent scenario, 3 agents, "), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("corridor_01_f4.corridor.pbtxt: ok (corridor scenario, 8 flights, "),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("corridor_tube.pbtxt: ok (corridor scenario, "), std::string::npos);
#ifdef UTM_HAVE_COSIM
  EXPECT_NE(r.out.find("delivery.cosim.pbtxt: ok (co-simulation scenario, 2 deliveries, "),
            std::string::npos)
      << r.out;
#endif
}

TEST_F(CliTest, ValidateRejectsFilesOfNoKindAndOfMixedKinds) {
  const fs::path empty = writeScenario("empty.pbtxt", "");
  const fs::path garbage = writeScenario("garbage.pbtxt", std::string("\x7f\x45LF\x02\x01{{", 8));
  const fs::path mixed =
      writeScenario("mixed.pbtxt", std::string(kGoodScenario) + "vertiport { id: \"A\" }\n");
  const fs::path good = writeScenario("good.pbtxt", kGoodScenario);
  const Result r = utm("validate " + quote(empty.string()) + " " + quote(garbage.string()) + " " +
                       quote(mixed.string()) + " " + quote(good.string()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("empty.pbtxt:1:1: error: no fields; cannot tell the kind of this file"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(std::regex_search(r.err, std::regex("garbage\\.pbtxt:1:\\d+: error: "))) << r.err;
  EXPECT_NE(r.err.find("mixed.pbtxt:4:1: error: vertiport: a field of a corridor scenario in a "
                       "three-agent scenario"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 3) << r.err;
  EXPECT_NE(r.out.find("good.pbtxt: ok (three-agent scenario"), std::string::npos) << r.out;
}

// A command given a file of another kind names the file's kind and the commands to use
// (`utm serve` takes corridors: tests/tools/interop/traci/serve_corridor_test.py).
TEST_F(CliTest, RunOnACorridorFileNamesTheCorridorCommands) {
  const std::string corridor = shipped(kCorridor01);
  const Result r = utm("run " + quote(corridor));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_EQ(r.err.rfind(corridor + ":", 0), 0u) << r.err;
  EXPECT_NE(
      r.err.find("so this file is a corridor scenario, not a three-agent scenario; use "
                 "`utm serve`, `utm cosim`, `utm sweep` (or `utm regress` on its folder) for a "
                 "corridor scenario"),
      std::string::npos)
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST_F(CliTest, RunOnACosimFileNamesTheCosimCommand) {
  const Result r = utm("run " + quote(shipped("cosim/delivery.cosim.pbtxt")));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("delivery.cosim.pbtxt:7:1: error: utm_scenario: a field of a "
                       "co-simulation scenario, so this file is a co-simulation scenario, not a "
                       "three-agent scenario; use `utm cosim` for a co-simulation scenario"),
            std::string::npos)
      << r.err;
}

TEST_F(CliTest, SweepOnAThreeAgentFileNamesTheRunCommand) {
  const fs::path out = path("sweep");
  const Result r = utm("sweep " + quote(stock("phase1")) + " --densities 4 --no-plots --out " +
                       quote(out.string()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("so this file is a three-agent scenario, not a corridor scenario; use "
                       "`utm run` or `utm serve` for a three-agent scenario"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out / "sweep.csv"));
}

#ifdef UTM_HAVE_COSIM
// Corridors are co-simulated with a SUMO network given on the command line (a run with one:
// interop_cosim_corridor).
TEST_F(CliTest, CosimOnACorridorFileNeedsASumoConfiguration) {
  const Result r = utm("cosim " + quote(shipped(kCorridor01)));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("a corridor co-simulation needs --sumo-cfg"), std::string::npos) << r.err;
}
#endif

TEST_F(CliTest, SumoTraceExporterReadsTheFcd) {
  const fs::path exporter = "/usr/share/sumo/tools/traceExporter.py";
  if (!fs::exists(exporter) || std::system("command -v python3 >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "sumo-tools (traceExporter.py) or python3 not installed";
  }
  const fs::path fcd = path("phase1.xml"), ipg = path("phase1.ipg");
  ASSERT_EQ(utm("run " + quote(stock("phase1")) + " --fcd-output " + quote(fcd.string())).exit_code,
            0);
  const std::string cmd = "SUMO_HOME=/usr/share/sumo python3 " + quote(exporter.string()) +
                          " --fcd-input " + quote(fcd.string()) + " --ipg-output " +
                          quote(ipg.string()) + " >" + quote(path("te.log").string()) + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << readFile(path("te.log"));

  // Vehicle records of our FCD, in file order.
  struct Rec {
    double t, x, y, z, angle;
  };
  std::vector<Rec> want;
  {
    const std::string xml = readFile(fcd);
    const std::regex step(R"re(<timestep time="([-0-9.]+)">)re");
    const std::regex veh(
        R"re(<vehicle id="[^"]*" x="([-0-9.]+)" y="([-0-9.]+)" z="([-0-9.]+)" angle="([-0-9.]+)")re");
    double t = 0;
    std::istringstream lines(xml);
    for (std::string line; std::getline(lines, line);) {
      std::smatch m;
      if (std::regex_search(line, m, step)) t = std::stod(m[1]);
      if (std::regex_search(line, m, veh)) {
        want.push_back({t, std::stod(m[1]), std::stod(m[2]), std::stod(m[3]), std::stod(m[4])});
      }
    }
  }
  ASSERT_GT(want.size(), 100u);
  std::vector<Rec> got;
  std::istringstream lines(readFile(ipg));
  for (std::string line; std::getline(lines, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream f(line);
    Rec r{};
    f >> r.t >> r.x >> r.y >> r.z >> r.angle;
    ASSERT_FALSE(f.fail()) << line;
    got.push_back(r);
  }
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t k = 0; k < want.size(); ++k) {
    EXPECT_NEAR(got[k].t, want[k].t, 1e-6) << k;
    EXPECT_NEAR(got[k].x, want[k].x, 1e-3) << k;
    EXPECT_NEAR(got[k].y, want[k].y, 1e-3) << k;
    EXPECT_NEAR(got[k].z, want[k].z, 1e-3) << k;
    EXPECT_NEAR(got[k].angle, want[k].angle, 1e-2) << k;
  }
}

// Issue 4's targets for the shipped Phase 3 policies, on the full 200-episode evaluation:
// attribution consistency, and the three sanity checks (randomisation, deletion, IG).
TEST_F(CliTest, ExplainShippedPoliciesPassTheSanityChecks) {
  for (int scenario : {1, 2}) {
    const fs::path out = path("explain" + std::to_string(scenario));
    const Result r = utm("explain --scenario " + std::to_string(scenario) + " --out " +
                         quote(out.string()) + " --json --no-plots");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["episodes"].get<int>(), 200);
    EXPECT_GE(j["spearman_mean"].get<double>(), 0.995) << scenario;
    EXPECT_LT(std::abs(j["randomisation_spearman_max_abs"].get<double>()), 0.3) << scenario;
    EXPECT_LT(j["deletion_auc_saliency"].get<double>(), j["deletion_auc_random"].get<double>());
    EXPECT_LT(j["ig_completeness_error"].get<double>(), 0.05) << scenario;
    EXPECT_TRUE(fs::exists(out / "report.html"));
    EXPECT_TRUE(fs::exists(out / "randomisation.csv"));
  }
}

// `utm explain --protocol robust` end to end on a few encounters: exit code, the robust.* keys,
// the positive control failing; bad protocol names and a paper run without --scenario are
// invalid input.
TEST_F(CliTest, ExplainRobustProtocolPrintsTheRobustKeys) {
  const fs::path out = path("explain_robust");
  const Result r =
      utm("explain --protocol robust --encounters 2 --draws 3 --splits 3 "
          "--max-decisions 200 --json --out " +
          quote(out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["robust"]["protocol"]["encounters"].get<int>(), 2);
  EXPECT_TRUE(j["robust"]["table3"]["hero"].contains("consistency_rho"));
  EXPECT_TRUE(j["robust"]["table3"]["random_control"].contains("transparency"));
  EXPECT_DOUBLE_EQ(j["robust"]["positive_control"]["p_value"].get<double>(), 1.0);
  EXPECT_TRUE(fs::exists(out / "table3.csv"));
  EXPECT_EQ(utm("explain --protocol nonsense").exit_code, 2);
  EXPECT_EQ(utm("explain --out " + quote(path("explain_none").string())).exit_code, 2);
  EXPECT_EQ(utm("explain --protocol robust --encounters 1").exit_code, 2);
}

// `utm shield` writes a shielded copy that `utm run` flies, refuses a bad slack and an
// Adversary checkpoint with exit 2 and no file, and --remove takes the shield off.
TEST_F(CliTest, ShieldAttachesAndRemovesAnEvasionShield) {
  const std::string hero = std::string(UTM_SOURCE_DIR) + "/policy/hero_robust.ckpt";
  const std::string adversary = std::string(UTM_SOURCE_DIR) + "/policy/adversary_phase2.ckpt";
  const fs::path out = path("shielded.ckpt");
  Result r = utm("shield --hero " + quote(hero) + " --out " + quote(out.string()) + " --slack -1");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("slack"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  r = utm("shield --hero " + quote(adversary) + " --out " + quote(out.string()));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_FALSE(fs::exists(out));
  r = utm("shield --hero " + quote(hero) + " --out " + quote(out.string()) + " --slack 0.5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("shielded, depth 3, slack 0.5"), std::string::npos) << r.out;
  const fs::path plain = path("plain.ckpt");
  r = utm("shield --hero " + quote(out.string()) + " --out " + quote(plain.string()) + " --remove");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("unshielded"), std::string::npos) << r.out;
  // The shielded Hero flies Scenario 1 from a copy of the stock file.
  std::string text = readFile(stock("scenario1"));
  const std::string from = "../../policy/hero_robust_shielded.ckpt";
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from)) {
    text.replace(at, from.size(), out.string());
  }
  const std::string adv_from = "../../policy/adversary_phase2.ckpt";
  text.replace(text.find(adv_from), adv_from.size(), adversary);
  const fs::path file = writeScenario("s1.pbtxt", text);
  r = utm("run " + quote(file.string()) + " --episodes 2");
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

// `utm shield --predictive` replaces an evasion shield by a predictive one, refuses bad models
// with exit 2 and no file, and --remove is not taken with it.
TEST_F(CliTest, ShieldAttachesAPredictiveShield) {
  const std::string hero = std::string(UTM_SOURCE_DIR) + "/policy/hero_robust.ckpt";
  const fs::path out = path("predictive.ckpt");
  const std::string args = "shield --hero " + quote(hero) + " --out " + quote(out.string());
  Result r = utm(args + " --predictive --leads 0,6");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("lead time 6"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  r = utm(args + " --predictive --min-fit 1.5");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("min_fit 1.5"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  r = utm(args + " --predictive --remove");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_FALSE(fs::exists(out));
  const fs::path evasion = path("evasion.ckpt");
  ASSERT_EQ(utm("shield --hero " + quote(hero) + " --out " + quote(evasion.string())).exit_code, 0);
  r = utm(args + " --predictive --belief-sharpness 21");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("belief_sharpness 21"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  r = utm("shield --hero " + quote(evasion.string()) + " --out " + quote(out.string()) +
          " --predictive --leads 0,0.5 --macro-steps 8 --min-fit 0.8 --fit-window 5 "
          "--belief-sharpness 0.5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("predictive shield, 2 pursuit models, 0 learned models, escapes held 8 "
                       "steps, belief sharpness 0.5"),
            std::string::npos)
      << r.out;
  const utm::policy::Checkpoint c = utm::policy::loadCheckpoint(out.string());
  EXPECT_FALSE(c.shield.has_value());
  ASSERT_TRUE(c.predictive_shield.has_value());
  EXPECT_EQ(c.predictive_shield->pursuit_leads_s, (std::vector<double>{0.0, 0.5}));
  EXPECT_EQ(c.predictive_shield->min_fit, 0.8);
  EXPECT_EQ(c.predictive_shield->fit_window, 5);
  EXPECT_EQ(c.predictive_shield->belief_sharpness, 0.5);
  // The paper's Adversary embedded as a learned opponent model; a Hero is refused as one.
  const std::string adversary = std::string(UTM_SOURCE_DIR) + "/policy/adversary_phase2.ckpt";
  r = utm(args + " --predictive --opponent-model " + quote(adversary));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("3 pursuit models, 1 learned models"), std::string::npos) << r.out;
  EXPECT_EQ(utm::policy::loadCheckpoint(out.string()).predictive_shield->opponent_checkpoints,
            std::vector<std::string>{
                utm::policy::serializeCheckpoint(utm::policy::loadCheckpoint(adversary))});
  fs::remove(out);
  r = utm(args + " --predictive --opponent-model " + quote(hero));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("not an unshielded Adversary MLP policy"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
