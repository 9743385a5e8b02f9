// Tests of --changes: the change-file reader (changes.hpp), the options, the
// problems' schedules and the report of what the changes cost.

#include "abt_bench/changes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "abt_bench/options.hpp"
#include "abt_bench/problems.hpp"
#include "abt_bench/report.hpp"

namespace {

using namespace abt::bench;

/// The UsageError message of `f()`, or a failure when it does not throw one.
template <class F>
std::string usage_error(F f) {
  try {
    f();
  } catch (const UsageError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    return message;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected a UsageError, got: " << e.what();
    return e.what();
  }
  ADD_FAILURE() << "expected a UsageError, nothing was thrown";
  return "";
}

std::string parse_error(const std::string& text) {
  return usage_error([&] { (void)parse_change_file(text, "test.json"); });
}

/// The one entry of a file with one change of `kind` with `fields`.
ChangeEntry entry_of(const std::string& fields, const std::string& kind = "k") {
  const ChangeFile f = parse_change_file(
      R"({"changes": [{"step": 1, ")" + kind + R"(": )" + fields + "}]}", "test.json");
  EXPECT_EQ(f.entries.size(), 1u);
  return f.entries.front();
}

#define EXPECT_HAS(text, part)                               \
  EXPECT_NE(std::string(text).find(part), std::string::npos) \
      << "'" << (part) << "' not in: " << (text)

/// A file written under the build folder (ABT_BENCH_TEST_DIR), removed at the end.
class TempFile {
 public:
  TempFile(const std::string& name, const std::string& text)
      : path_(std::string(ABT_BENCH_TEST_DIR) + "/" + name) {
    std::ofstream(path_) << text;
  }
  ~TempFile() { std::filesystem::remove(path_); }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

std::string shipped(const std::string& name) {
  return std::string(ABT_BENCH_CHANGES_DIR) + "/" + name;
}

// ---- the reader -------------------------------------------------------------------

TEST(BenchChanges, ReadsEntriesWithCommentsInTheFilesOrder) {
  const ChangeFile f = parse_change_file(R"(// a comment first
    {
      "problem": "tag",  // the problem
      /* a block comment */
      "changes": [
        {"step": 10, "remove_obstacles": {"from": [0, 0], "to": [2, 0]}},
        {"step": 5, "add_obstacles": {"from": [3, 6], "to": [4, 6]}},
        {"step": 5.0, "add_obstacles": {"from": [1, 1], "to": [1, 1]}}
      ]
    })",
                                         "tag-mid-wall.json");
  EXPECT_EQ(f.name, "tag-mid-wall.json");
  ASSERT_TRUE(f.problem);
  EXPECT_EQ(*f.problem, "tag");
  EXPECT_FALSE(f.size);
  ASSERT_EQ(f.entries.size(), 3u);
  EXPECT_EQ(f.entries[0].step, 10u);
  EXPECT_EQ(f.entries[0].kind, "remove_obstacles");
  EXPECT_EQ(f.entries[0].where, "tag-mid-wall.json: changes[0].remove_obstacles");
  EXPECT_EQ(f.entries[1].step, 5u);
  EXPECT_EQ(f.entries[2].step, 5u);  // 5.0 is a whole number
  EXPECT_EQ(f.entries[1].cell("from"), (std::array<int, 2>{3, 6}));
  EXPECT_EQ(f.entries[1].cell("to"), (std::array<int, 2>{4, 6}));
  EXPECT_EQ(change_steps(f.entries), (std::vector<ChangeStep>{{5, 2}, {10, 1}}));
}

TEST(BenchChanges, TheOptionalSizeIsRead) {
  const ChangeFile f =
      parse_change_file(R"({"size": [7, 8], "changes": [{"step": 0, "k": {}}]})", "f.json");
  ASSERT_TRUE(f.size);
  EXPECT_EQ(*f.size, (Size{7, 8}));
  EXPECT_HAS(parse_error(R"({"size": [7], "changes": [{"step": 0, "k": {}}]})"),
             "test.json: \"size\" must be [n, k]");
  EXPECT_HAS(parse_error(R"({"size": [0, 8], "changes": [{"step": 0, "k": {}}]})"),
             "two whole numbers >= 1");
}

TEST(BenchChanges, SyntaxErrorsNameTheFileLineAndColumn) {
  const std::string e = parse_error("// head\n{\"changes\": [\n  {\"step\": 5,}\n]}");
  EXPECT_HAS(e, "test.json: not valid JSON: ");
  EXPECT_HAS(e, "line 3, column");
  EXPECT_EQ(e.find("[json.exception"), std::string::npos) << e;
  EXPECT_HAS(parse_error(""), "test.json: not valid JSON");
  EXPECT_HAS(parse_error(R"({"changes": [{"step": 1, "k": {"x": 1e999}}]})"),
             "test.json: not valid JSON: number overflow");
}

TEST(BenchChanges, TheTopLevelIsChecked) {
  EXPECT_HAS(parse_error("[1, 2]"), "test.json: expected an object {\"changes\": [...]}");
  EXPECT_HAS(parse_error(R"({"problem": "tag"})"), "test.json: no \"changes\"");
  EXPECT_HAS(parse_error(R"({"changes": {}})"), "\"changes\" must be an array, got an object");
  EXPECT_HAS(parse_error(R"({"changes": []})"), "\"changes\" is empty");
  EXPECT_HAS(parse_error(R"({"changes": [{"step": 1, "k": {}}], "steps": 3})"),
             "test.json: unknown key \"steps\" at the top (expected problem, size, changes)");
  EXPECT_HAS(parse_error(R"({"problem": 3, "changes": [{"step": 1, "k": {}}]})"),
             "\"problem\" must be a problem's name");
  EXPECT_HAS(parse_error(R"({"changes": [{"step": 1, "k": {}}], "changes": []})"),
             "the key \"changes\" appears twice");
}

TEST(BenchChanges, EntriesNeedAWholeStepAndOneKind) {
  EXPECT_HAS(parse_error(R"({"changes": [3]})"),
             "test.json: changes[0]: expected an object such as");
  EXPECT_HAS(parse_error(R"({"changes": [{"k": {}}]})"), "test.json: changes[0]: no \"step\"");
  for (const char* bad : {"-1", "2.5", "\"5\"", "null", "1e12"}) {
    EXPECT_HAS(parse_error(std::string(R"({"changes": [{"step": )") + bad + R"(, "k": {}}]})"),
               "test.json: changes[0].step: expected a whole number >= 0");
  }
  EXPECT_HAS(parse_error(R"({"changes": [{"step": 1, "k": {}}, {"step": 2}]})"),
             "test.json: changes[1]: no change next to \"step\"");
  EXPECT_HAS(parse_error(R"({"changes": [{"step": 1, "a": {}, "b": {}}]})"),
             "changes[0]: 2 kinds of change (a, b); give one per entry");
  EXPECT_HAS(parse_error(R"({"changes": [{"step": 1, "step": 2, "k": {}}]})"),
             "the key \"step\" appears twice");
  EXPECT_HAS(parse_error(R"({"changes": [{"step": 1, "k": [1, 2]}]})"),
             "test.json: changes[0].k: expected an object of fields");
}

TEST(BenchChanges, FieldsAreNumbersOrArraysOfNumbers) {
  EXPECT_HAS(parse_error(R"({"changes": [{"step": 1, "k": {"from": "3,6"}}]})"),
             "test.json: changes[0].k.from: expected a number or an array of numbers, got a "
             "string \"3,6\"");
  EXPECT_HAS(parse_error(R"({"changes": [{"step": 1, "k": {"from": [[3, 6]]}}]})"),
             "changes[0].k.from: expected a number or an array of numbers");
  EXPECT_HAS(parse_error(R"({"changes": [{"step": 1, "k": {"on": true}}]})"), "got a boolean");
}

TEST(BenchChanges, ExpectFieldsNamesUnknownAndMissingFields) {
  const ChangeEntry e = entry_of(R"({"from": [1, 2], "too": [3, 4]})", "add_obstacles");
  EXPECT_HAS(usage_error([&] {
               e.expect_fields({"from", "to"});
             }),
             "test.json: changes[0].add_obstacles: unknown field \"too\" (add_obstacles has: "
             "from, to)");
  const ChangeEntry m = entry_of(R"({"from": [1, 2]})", "add_obstacles");
  EXPECT_HAS(usage_error([&] {
               m.expect_fields({"from", "to"});
             }),
             "changes[0].add_obstacles: the field \"to\" is missing (add_obstacles has: from, to)");
  EXPECT_NO_THROW(m.expect_fields({"from"}));
}

TEST(BenchChanges, TypedFieldsSayWhatTheyExpected) {
  const ChangeEntry e = entry_of(
      R"({"rock": 3, "half": 2.5, "big": 3000000000, "value": -7.25, "cell": [3, 6],
          "short": [3], "frac": [3, 6.5], "point": [1, 2.5, 16], "flat": [1, 2]})");
  EXPECT_EQ(e.integer("rock"), 3);
  EXPECT_HAS(usage_error([&] { (void)e.integer("half"); }),
             "test.json: changes[0].k.half: expected a whole number, got 2.5");
  EXPECT_HAS(usage_error([&] { (void)e.integer("big"); }), "expected a whole number");
  EXPECT_EQ(e.number("value"), -7.25);
  EXPECT_EQ(e.number("rock"), 3.0);
  EXPECT_HAS(usage_error([&] { (void)e.number("cell"); }),
             "changes[0].k.cell: expected a finite number, got [3,6]");
  EXPECT_EQ(e.cell("cell"), (std::array<int, 2>{3, 6}));
  EXPECT_HAS(usage_error([&] { (void)e.cell("short"); }),
             "changes[0].k.short: expected a cell [row, col], two whole numbers, got [3]");
  EXPECT_HAS(usage_error([&] { (void)e.cell("frac"); }), "got [3,6.5]");
  EXPECT_HAS(usage_error([&] { (void)e.cell("rock"); }), "expected a cell");
  EXPECT_EQ(e.vector3("point"), (std::array<double, 3>{1.0, 2.5, 16.0}));
  EXPECT_HAS(usage_error([&] { (void)e.vector3("flat"); }),
             "changes[0].k.flat: expected a point [x, y, z], three finite numbers, got [1,2]");
  EXPECT_HAS(usage_error([&] { (void)e.number("absent"); }),
             "changes[0].k: the field \"absent\" is missing");
}

TEST(BenchChanges, ReadingAFileNamesThePathAndTheReason) {
  const TempFile file("abt_bench_changes_ok.json",
                      "// ok\n{\"changes\": [{\"step\": 2, \"k\": {\"x\": 1}}]}\n");
  const ChangeFile f = read_change_file(file.path());
  EXPECT_EQ(f.path, file.path());
  EXPECT_EQ(f.name, "abt_bench_changes_ok.json");  // entries name the file without folders
  ASSERT_EQ(f.entries.size(), 1u);
  EXPECT_EQ(f.entries[0].where, "abt_bench_changes_ok.json: changes[0].k");

  const std::string missing = std::string(ABT_BENCH_TEST_DIR) + "/abt_bench_no_such_file.json";
  EXPECT_HAS(usage_error([&] { (void)read_change_file(missing); }),
             "--changes '" + missing + "' cannot be read: No such file or directory");
  EXPECT_HAS(usage_error([&] { (void)read_change_file(ABT_BENCH_TEST_DIR); }), "is a directory");

  const TempFile bad("abt_bench_changes_bad.json", "{\n\"changes\": [\n{\"step\" 2}]}");
  EXPECT_HAS(usage_error([&] { (void)read_change_file(bad.path()); }),
             "abt_bench_changes_bad.json: not valid JSON: parse error at line 3");
}

TEST(BenchChanges, TheFileMustMatchTheProblemAndSize) {
  ChangeFile f;
  f.name = "f.json";
  f.problem = "tag";
  BenchConfig c;
  c.problem = "rocksample";
  c.size = Size{7, 8};
  EXPECT_HAS(usage_error([&] { check_change_file_matches(f, c); }),
             "f.json is for the problem 'tag' (its \"problem\" key), not 'rocksample'");
  f.problem = "rocksample";
  EXPECT_NO_THROW(check_change_file_matches(f, c));
  f.size = Size{11, 11};
  EXPECT_HAS(usage_error([&] { check_change_file_matches(f, c); }),
             "f.json is for the size 11,11 (its \"size\" key), not 7,8 (--size)");
  f.size = Size{7, 8};
  EXPECT_NO_THROW(check_change_file_matches(f, c));
  c.problem = "tag";
  c.size.reset();
  f.problem.reset();
  EXPECT_HAS(usage_error([&] { check_change_file_matches(f, c); }), "but tag has no size");
}

// ---- the command line ------------------------------------------------------------------

ParseOutcome parse(std::vector<std::string> args) {
  ProblemInfo still{"still", "cannot change", {}, {}};
  ProblemInfo moving{"moving", "can change", {}, {}};
  moving.supports_changes = true;
  const std::vector<ProblemInfo> problems = {still, moving};
  return parse_command_line(args, problems);
}

TEST(BenchChangeOptions, ChangesAndRebuild) {
  ParseOutcome out = parse({"--problem", "moving", "--episodes", "5", "--changes", "c.json"});
  ASSERT_TRUE(out.config) << out.error;
  EXPECT_EQ(out.config->changes_path, "c.json");
  EXPECT_EQ(out.config->change_handling, abt::ChangeHandling::repair);

  out = parse(
      {"--problem", "moving", "--episodes", "5", "--changes", "c.json", "--rebuild-on-changes"});
  ASSERT_TRUE(out.config) << out.error;
  EXPECT_EQ(out.config->change_handling, abt::ChangeHandling::rebuild);

  out = parse({"--problem", "moving", "--episodes", "5"});
  ASSERT_TRUE(out.config) << out.error;
  EXPECT_TRUE(out.config->changes_path.empty());
}

TEST(BenchChangeOptions, MisuseIsAUsageError) {
  ParseOutcome out = parse({"--problem", "still", "--episodes", "5", "--changes", "c.json"});
  EXPECT_FALSE(out.config);
  EXPECT_EQ(out.exit_code, 2);
  EXPECT_HAS(out.error, "still does not support model changes");

  out = parse({"--problem", "moving", "--episodes", "5", "--rebuild-on-changes"});
  EXPECT_FALSE(out.config);
  EXPECT_HAS(out.error, "--rebuild-on-changes needs --changes FILE");

  out = parse({"--problem", "moving", "--episodes", "5", "--changes", ""});
  EXPECT_FALSE(out.config);
  EXPECT_HAS(out.error, "--changes '' is not a file name");
}

/// The model of the row `p` at its default size.
BenchModel load_default(const Problem& p) {
  ModelRequest request;
  if (!p.info.sizes.empty()) request.size = p.info.sizes.front();
  return p.load(request);
}

TEST(BenchChangeOptions, TheTableSaysWhichProblemsChange) {
  for (const char* name : {"tag", "rocksample"}) {
    const Problem* p = find_problem(name);
    ASSERT_NE(p, nullptr);
    EXPECT_TRUE(p->info.supports_changes) << name;
    EXPECT_TRUE(load_default(*p).prepare_with_changes) << name;
  }
  const Problem* tiger = find_problem("tiger");
  ASSERT_NE(tiger, nullptr);
  EXPECT_FALSE(tiger->info.supports_changes);
  EXPECT_FALSE(load_default(*tiger).prepare_with_changes);
  if (const Problem* sar = find_problem("sar")) {
    EXPECT_TRUE(sar->info.supports_changes);
    EXPECT_TRUE(load_default(*sar).prepare_with_changes);
  }
  if (const Problem* file = find_problem("file")) {
    EXPECT_FALSE(file->info.supports_changes);
  }
}

// ---- the problems' schedules -------------------------------------------------------------

EpisodeRunner prepare(const std::string& problem, const ChangeFile& file,
                      abt::ChangeHandling how = abt::ChangeHandling::repair) {
  const Problem* p = find_problem(problem);
  EXPECT_NE(p, nullptr) << problem;
  BenchConfig c;
  c.problem = problem;
  c.episodes = 100;
  c.max_steps = 12;
  c.min_particles = 300;
  const BenchModel model = load_default(*p);
  const Settings s = resolve_settings(c, model.defaults);
  return model.prepare_with_changes(s, ChangeRequest{file.entries, how});
}

std::string schedule_error(const std::string& problem, const std::string& text) {
  const ChangeFile f = parse_change_file(text, "test.json");
  return usage_error([&] { (void)prepare(problem, f); });
}

TEST(BenchChangeSchedules, TagRunsWithTheChangesAtTheirSteps) {
  const ChangeFile f = parse_change_file(R"({"changes": [
      {"step": 3, "remove_obstacles": {"from": [0, 0], "to": [2, 0]}},
      {"step": 1, "add_obstacles": {"from": [3, 6], "to": [4, 6]}},
      {"step": 3, "remove_obstacles": {"from": [0, 0], "to": [0, 4]}}]})",
                                         "test.json");
  for (const auto how : {abt::ChangeHandling::repair, abt::ChangeHandling::rebuild}) {
    const EpisodeRunner runner = prepare("tag", f, how);
    EXPECT_TRUE(runner.reference.empty());
    const abt::EpisodeResult a = runner.run(abt::derive_seed(5, 0));
    const abt::EpisodeResult b = runner.run(abt::derive_seed(5, 0));
    EXPECT_EQ(a.discounted_return, b.discounted_return);
    ASSERT_GE(a.steps, 4u) << "the episode ended before the changes";
    ASSERT_EQ(a.changes.size(), 2u);
    EXPECT_EQ(a.changes[0].step, 1u);
    EXPECT_EQ(a.changes[1].step, 3u);
    if (how == abt::ChangeHandling::rebuild) {
      EXPECT_GT(a.changes[0].result.episodes_rerun, 0u);
      EXPECT_EQ(a.changes[0].result.episodes_kept, 0u);
    } else {
      EXPECT_EQ(a.changes[0].result.episodes_rerun, 0u);
    }
  }
}

TEST(BenchChangeSchedules, UnknownKindsAndFieldsNameTheEntry) {
  EXPECT_HAS(schedule_error("tag", R"({"changes": [{"step": 1, "add_wall": {}}]})"),
             "test.json: changes[0].add_wall: unknown kind of change \"add_wall\" for tag (its "
             "kinds: add_obstacles, remove_obstacles)");
  EXPECT_HAS(
      schedule_error("tag", R"({"changes": [{"step": 1, "add_obstacles": {"from": [1, 1]}}]})"),
      "changes[0].add_obstacles: the field \"to\" is missing");
  EXPECT_HAS(
      schedule_error("rocksample",
                     R"({"changes": [{"step": 1, "rock_value": {"rock": 1, "value": [1]}}]})"),
      "changes[0].rock_value.value: expected a finite number");
  EXPECT_HAS(schedule_error("rocksample", R"({"changes": [{"step": 1, "move": {"rock": 1}}]})"),
             "(its kinds: rock_value, move_rock, forbid_cells, allow_cells)");
}

TEST(BenchChangeSchedules, TheModelsOwnChecksNameTheEntryBeforeAnyRun) {
  // A cell outside the map: abt::models::Tag says so, the entry is named.
  EXPECT_HAS(schedule_error("tag", R"({"changes": [
      {"step": 0, "add_obstacles": {"from": [3, 6], "to": [4, 6]}},
      {"step": 1, "add_obstacles": {"from": [3, 6], "to": [5, 6]}}]})"),
             "test.json: changes[1].add_obstacles: abt::models::Tag: cell (5, 6) is outside the 5 "
             "x 10 map");
  EXPECT_HAS(schedule_error("tag", R"({"changes": [
      {"step": 1, "add_obstacles": {"from": [300, 6], "to": [4, 6]}}]})"),
             "changes[0].add_obstacles.from: cell (300, 6) is outside the 5 x 10 map");
  // The schedule is checked in step order: the wall of step 2 fills the
  // whole map once the one of step 1 is there, wherever it is in the file.
  EXPECT_HAS(schedule_error("tag", R"({"changes": [
      {"step": 2, "add_obstacles": {"from": [3, 0], "to": [4, 9]}},
      {"step": 1, "add_obstacles": {"from": [0, 5], "to": [2, 7]}}]})"),
             "test.json: changes[0].add_obstacles: abt::models::Tag: adding obstacles");
  EXPECT_HAS(schedule_error("rocksample", R"({"changes": [
      {"step": 4, "rock_value": {"rock": 8, "value": 5}}]})"),
             "test.json: changes[0].rock_value: abt::models::RockSample: rock 8 does not exist");
  EXPECT_HAS(schedule_error("rocksample", R"({"changes": [
      {"step": 4, "move_rock": {"rock": 0, "to": [1, 5]}}]})"),
             "changes[0].move_rock: abt::models::RockSample: rock 0 cannot move to (1, 5), which "
             "holds rock 1");
}

TEST(BenchChangeSchedules, SarChangesAreChecked) {
  if (find_problem("sar") == nullptr) GTEST_SKIP() << "built without abt::sar";
  EXPECT_HAS(schedule_error("sar", R"({"changes": [
      {"step": 1, "obstacle_found": {"min": [1000, 0, 0], "max": [1001, 1, 1]}}]})"),
             "test.json: changes[0].obstacle_found: ObstacleFound.box:");
  EXPECT_HAS(
      schedule_error("sar", R"({"changes": [{"step": 1, "ground_seen": {"uav": [4, 4, 0]}}]})"),
      "changes[0].ground_seen.uav: the height z must be > 0");
  EXPECT_HAS(schedule_error("sar", R"({"changes": [{"step": 1, "ground_seen": {"uav": [4, 4]}}]})"),
             "changes[0].ground_seen.uav: expected a point [x, y, z]");
  EXPECT_HAS(schedule_error("sar", R"({"changes": [{"step": 1, "obstacle": {}}]})"),
             "(its kinds: obstacle_found, ground_seen)");
}

TEST(BenchChangeSchedules, TheShippedFilesFitTheirProblems) {
  struct Shipped {
    const char* file;
    const char* problem;
  };
  for (const Shipped& s :
       {Shipped{"tag-mid-wall.json", "tag"}, Shipped{"rocksample-changes.json", "rocksample"},
        Shipped{"sar-obstacle.json", "sar"}}) {
    const Problem* p = find_problem(s.problem);
    if (p == nullptr) continue;  // sar, when built without it
    const ChangeFile f = read_change_file(shipped(s.file));
    ASSERT_TRUE(f.problem) << s.file;
    EXPECT_EQ(*f.problem, s.problem);
    BenchConfig c;
    c.problem = s.problem;
    if (!p->info.sizes.empty()) c.size = p->info.sizes.front();
    EXPECT_NO_THROW(check_change_file_matches(f, c)) << s.file;
    EXPECT_NO_THROW((void)prepare(s.problem, f)) << s.file;
  }
  // The issue's scenario: a wall across the lower corridor at step 5, walls
  // removed at step 10.
  const ChangeFile tag = read_change_file(shipped("tag-mid-wall.json"));
  EXPECT_EQ(change_steps(tag.entries), (std::vector<ChangeStep>{{5, 1}, {10, 2}}));
  EXPECT_EQ(tag.entries[0].kind, "add_obstacles");
  EXPECT_EQ(tag.entries[0].cell("from"), (std::array<int, 2>{3, 6}));
  EXPECT_EQ(tag.entries[0].cell("to"), (std::array<int, 2>{4, 6}));
  EXPECT_EQ(tag.entries[1].kind, "remove_obstacles");
}

// ---- the report ------------------------------------------------------------------------------

abt::ChangeRecord change(std::size_t step, double cpu, double wall, std::size_t kept,
                         std::size_t repaired, std::size_t removed, bool moved = false) {
  abt::ChangeRecord c;
  c.step = step;
  c.cpu_seconds = cpu;
  c.wall_seconds = wall;
  c.result.states_affected = 10 * step;
  c.result.entries_affected = 100;
  c.result.episodes_kept = kept;
  c.result.episodes_repaired = repaired;
  c.result.episodes_rerouted = repaired / 2;
  c.result.episodes_removed = removed;
  c.result.particles_resampled = removed;
  c.result.model_steps = 7;
  c.result.root_particles = 1000;
  c.true_state_moved = moved;
  return c;
}

std::vector<RunFigures> runs_with_changes() {
  std::vector<RunFigures> runs(3);
  for (std::size_t i = 0; i < runs.size(); ++i) runs[i].run = i;
  runs[0].changes = {change(5, 0.001, 0.002, 600, 400, 100, true),
                     change(10, 0.004, 0.004, 1000, 0, 0)};
  runs[1].changes = {change(5, 0.003, 0.004, 800, 200, 0)};
  runs[2].changes = {change(5, 0.002, 0.003, 700, 300, 50)};
  return runs;
}

TEST(BenchChangeReport, SummariesPerStepOverTheRunsThatReachedIt) {
  const auto runs = runs_with_changes();
  const std::vector<ChangeStep> steps = {{5, 1}, {10, 2}, {20, 1}};
  const auto s = summarize_changes(runs, steps);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0].step, 5u);
  EXPECT_EQ(s[0].runs, 3u);
  EXPECT_EQ(s[0].runs_reached, 3u);
  EXPECT_NEAR(s[0].median_cpu_ms, 2.0, 1e-9);
  EXPECT_NEAR(s[0].mean_cpu_ms, 2.0, 1e-9);
  EXPECT_NEAR(s[0].median_wall_ms, 3.0, 1e-9);
  EXPECT_NEAR(s[0].mean_wall_ms, 3.0, 1e-9);
  EXPECT_NEAR(s[0].episodes_kept, 700.0, 1e-9);
  EXPECT_NEAR(s[0].episodes_repaired, 300.0, 1e-9);
  EXPECT_NEAR(s[0].episodes_removed, 50.0, 1e-9);
  EXPECT_NEAR(s[0].kept_share, 0.7, 1e-12);  // 2100 of 3000
  EXPECT_EQ(s[0].true_state_moved, 1u);
  EXPECT_EQ(s[1].runs_reached, 1u);
  EXPECT_EQ(s[1].changes, 2u);
  EXPECT_NEAR(s[1].median_wall_ms, 4.0, 1e-9);
  EXPECT_NEAR(s[1].kept_share, 1.0, 1e-12);
  EXPECT_EQ(s[2].runs_reached, 0u);
  EXPECT_TRUE(std::isnan(s[2].mean_cpu_ms));
  EXPECT_TRUE(std::isnan(s[2].median_cpu_ms));
}

TEST(BenchChangeReport, ARebuildKeepsNothing) {
  std::vector<RunFigures> runs(1);
  abt::ChangeRecord c = change(5, 0.01, 0.01, 0, 0, 1000);
  c.result.episodes_rerun = 900;
  runs[0].changes = {c};
  const std::vector<ChangeStep> steps = {{5, 1}};
  const auto s = summarize_changes(runs, steps);
  EXPECT_EQ(s[0].kept_share, 0.0);
  EXPECT_EQ(s[0].episodes_rerun, 900.0);
}

TEST(BenchChangeReport, RenderedPerStepWithBothClocks) {
  const auto runs = runs_with_changes();
  const std::vector<ChangeStep> steps = {{5, 1}, {10, 2}, {20, 1}};
  const std::string text = render_changes(summarize_changes(runs, steps), Clock::cpu);
  EXPECT_HAS(text, "model changes per step");
  EXPECT_HAS(text, "step 5 ");
  EXPECT_HAS(text, "1 change, reached by 3 of 3 runs");
  EXPECT_HAS(text, "median 2.00 ms CPU (counted), 3.00 ms wall");
  EXPECT_HAS(text, "300 repaired (150 rerouted), 700 kept (70.0%), 50 removed, 0 rerun");
  EXPECT_HAS(text, "in 1 of 3 runs");
  EXPECT_HAS(text, "2 changes, reached by 1 of 3 runs");
  EXPECT_HAS(text, "step 20");
  EXPECT_HAS(text, "reached by 0 of 3 runs");
  const std::string wall = render_changes(summarize_changes(runs, steps), Clock::wall);
  EXPECT_HAS(wall, "median 3.00 ms wall (counted), 2.00 ms CPU");
}

TEST(BenchChangeReport, HeaderPerRunRowsAndJson) {
  const std::vector<ChangeStep> steps = {{5, 1}, {10, 2}};
  EXPECT_EQ(describe_changes("c/tag.json", steps, abt::ChangeHandling::repair),
            "c/tag.json, 2 change steps (steps 5, 10), repaired (ABT's history repair)");
  EXPECT_HAS(
      describe_changes("c/tag.json", std::span(steps).first(1), abt::ChangeHandling::rebuild),
      "1 change step (step 5), rebuilt from scratch");

  const auto runs = runs_with_changes();
  const std::string rows = render_runs(runs, Clock::cpu, true);
  EXPECT_HAS(rows, "changes (step: cpu ms)");
  EXPECT_HAS(rows, "5: 1.00, 10: 4.00");
  EXPECT_EQ(render_runs(runs, Clock::cpu).find("changes"), std::string::npos);

  BenchConfig c;
  c.problem = "tag";
  c.episodes = 10;
  Settings s;
  EXPECT_FALSE(run_record(c, s, runs[0]).at("options").contains("changes_file"));
  EXPECT_FALSE(run_record(c, s, runs[0]).at("result").contains("changes"));
  c.changes_path = "c/tag.json";
  c.change_handling = abt::ChangeHandling::rebuild;
  const nlohmann::json j = run_record(c, s, runs[0]);
  EXPECT_EQ(j.at("options").at("changes_file"), "c/tag.json");
  EXPECT_EQ(j.at("options").at("change_handling"), "rebuild");
  const auto& changes = j.at("result").at("changes");
  ASSERT_EQ(changes.size(), 2u);
  EXPECT_EQ(changes[0].at("step"), 5);
  EXPECT_EQ(changes[0].at("cpu_seconds"), 0.001);
  EXPECT_EQ(changes[0].at("wall_seconds"), 0.002);
  EXPECT_EQ(changes[0].at("episodes_kept"), 600);
  EXPECT_EQ(changes[0].at("episodes_repaired"), 400);
  EXPECT_EQ(changes[0].at("episodes_rerouted"), 200);
  EXPECT_EQ(changes[0].at("episodes_removed"), 100);
  EXPECT_EQ(changes[0].at("true_state_moved"), true);
  for (const char* key : {"states_affected", "entries_affected", "particles_resampled",
                          "episodes_rerun", "model_steps", "root_particles"}) {
    EXPECT_TRUE(changes[0].contains(key)) << key;
  }
}

TEST(BenchChangeRun, TagBenchmarkReportsTheChanges) {
  BenchConfig c;
  c.problem = "tag";
  c.runs = 2;
  c.episodes = 100;
  c.min_particles = 300;
  c.max_steps = 12;
  c.progress = false;
  c.per_run = true;
  c.changes_path = shipped("tag-mid-wall.json");
  std::ostringstream out, err;
  EXPECT_EQ(run_benchmark(c, out, err), 0);
  const std::string text = out.str();
  EXPECT_HAS(text, "model changes");
  EXPECT_HAS(text, "tag-mid-wall.json, 2 change steps (steps 5, 10), repaired");
  EXPECT_HAS(text, "model changes per step");
  EXPECT_HAS(text, "step 5 ");
  EXPECT_HAS(text, "step 10 ");
  EXPECT_HAS(text, "changes (step: cpu ms)");

  c.problem = "rocksample";
  c.size = Size{7, 8};
  std::ostringstream out2, err2;
  EXPECT_HAS(usage_error([&] { (void)run_benchmark(c, out2, err2); }),
             "tag-mid-wall.json is for the problem 'tag' (its \"problem\" key), not 'rocksample'");
}

}  // namespace
