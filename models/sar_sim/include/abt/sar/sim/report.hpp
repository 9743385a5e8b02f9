#pragma once
/// What a mission leaves for people: the paper's two tables beside the
/// paper's figures (Markdown), the reported victim locations as GeoJSON and
/// CSV in WGS84 for a rescue team, a JSON log per run (alone, or one a line
/// over many runs), and SVG pictures of the survey area, the flown paths, the
/// belief particles and a heatmap of reported locations (the paper's heatmap
/// figures), and a chart that sums up an evaluation.

#include <iosfwd>
#include <span>
#include <string>

#include "abt/sar/sim/evaluation.hpp"
#include "abt/sar/sim/mission.hpp"
#include "abt/sar/sim/scenario.hpp"

namespace abt::sar {

/// Tab. metrics_rgb and Tab. duration_rgb in the paper's layout, each row
/// with the paper's figures beside ours, in Markdown. The paper's rows come
/// first in its order (mission, offboard, hybrid at L1, then at L2), then the
/// others as given; percentages have one decimal, times two, and a figure
/// that is missing (NaN, or none in the paper) is "-".
[[nodiscard]] std::string format_tables(std::span<const EvaluationCell> cells);

/// A FeatureCollection of Point features (lon, lat), one per reported victim
/// of every run, with properties mode, site, run seed, time, confidence,
/// frames and whether it was within the match radius of the truth.
void write_reports_geojson(std::ostream& out, const SimScenario& scenario,
                           std::span<const RunRecord> runs);
/// The same as CSV: mode,site,seed,time_s,latitude,longitude,x_m,y_m,confidence,frames,true_victim
/// (degrees to 7 decimals, metres to 3). Both throw abt::InvalidArgument
/// naming the run for a non-finite reported location.
void write_reports_csv(std::ostream& out, const SimScenario& scenario,
                       std::span<const RunRecord> runs);
/// One run as JSON: settings summary, outcome, reports, inspections,
/// detections, steps (action, observation, planning time), path. A log:
/// non-finite numbers are written as null, not refused.
void write_run_json(std::ostream& out, const SimScenario& scenario, const RunRecord& run);
/// The runs' logs as JSON lines (abt::support::JsonLines), one run a line, in
/// the order given: each line is write_run_json's document without its line
/// breaks (its indentation stays), flushed as it is written.
void write_runs_jsonl(std::ostream& out, const SimScenario& scenario,
                      std::span<const RunRecord> runs);

/// The pictures share one frame: 10 px per metre (fewer when the map would
/// pass 900 px), north up, a grid and a scale bar of a round length (10 m for
/// the paper's area), a north arrow, a title and a legend. Their elements
/// carry classes (survey-area, cylinder, box, look-alike, victim-site, run,
/// track-survey, track-planner, detection, report, footprint, particle, uav,
/// heat-cell with data-count, match-radius) for tools and tests. They throw
/// abt::InvalidArgument for a scenario without a survey polygon, a
/// non-finite point of a run (naming the run), or a heatmap cell that is not
/// positive and finite.
///
/// The survey area with the obstacles (tree, car), the look-alikes and the
/// victim sites, to scale, north up, with a metre scale bar.
void write_map_svg(std::ostream& out, const SimScenario& scenario);
/// The map with the flown path of each run (one colour per mode, the
/// planner's part drawn distinctly), the detections and the reports.
void write_paths_svg(std::ostream& out, const SimScenario& scenario,
                     std::span<const RunRecord> runs);
/// The map with the belief's victim particles at one step, the UAV and its
/// footprint there, and the true victim.
void write_particles_svg(std::ostream& out, const SimScenario& scenario, const RunRecord& run,
                         const ParticleSnapshot& snapshot);
/// The map with a heatmap (cell counts, `cell` m) of the locations reported
/// over the runs, and the true victim sites.
void write_heatmap_svg(std::ostream& out, const SimScenario& scenario,
                       std::span<const RunRecord> runs, double cell = 1.0);

/// The evaluation at a glance, a chart rather than a map: per site (a group
/// labelled with its name, in the order the cells first name them) and per
/// mode (in its colour, named in the legend), the share of runs with a true
/// and with a false positive as bars on a 0-100 % axis, and the mean time to
/// locate the victim as a bar on a seconds axis from 0, with an error bar of
/// +-2 SE; a cell that located nothing has no time bar but the note "none
/// located". The title names the scenario and the runs. Elements carry
/// classes (site with data-site, site-label; tp-bar, fp-bar, time-bar,
/// time-error, no-time with data-mode and data-site; percent-axis and
/// time-axis with their tick lines, class tick and data-value; legend) for
/// tools and tests. A share
/// that is NaN (a cell without runs) draws no bar; one outside [0, 1], or a
/// negative or infinite time, throws abt::InvalidArgument naming the cell.
void write_summary_svg(std::ostream& out, const SimScenario& scenario,
                       std::span<const EvaluationCell> cells);

}  // namespace abt::sar
