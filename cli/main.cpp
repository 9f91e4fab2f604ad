// kinerr command-line tool. Library exceptions are turned into a one-line message and an exit
// code here, once: 2 for bad input (configuration, parameters, limits), 3 for a run whose
// cross-check disagrees under fourier.unresolved: error, 1 for anything else.
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "kinerr/app/allocate.hpp"
#include "kinerr/app/config.hpp"
#include "kinerr/app/io.hpp"
#include "kinerr/app/output_set.hpp"
#include "kinerr/app/plot.hpp"
#include "kinerr/app/resources.hpp"
#include "kinerr/app/run.hpp"
#include "kinerr/app/spatial.hpp"
#include "kinerr/app/sweep.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/se2/exact.hpp"
#include "progress_bar.hpp"

namespace {

/// Messages quote user text (keys, cells, paths), which may hold line breaks: print one line.
std::string one_line(std::string message) {
  for (std::size_t i = 0; (i = message.find_first_of("\r\n", i)) != std::string::npos;)
    message.replace(i, 1, message[i] == '\n' ? "\\n" : "\\r");
  return message;
}

/// --progress, --max-memory-gb, --max-seconds (docs/resources.md).
struct RunFlags {
  kinerr_cli::ProgressMode progress = kinerr_cli::ProgressMode::automatic;
  double max_memory_gb = 0.0, max_seconds = 0.0;  // 0: the configuration's (or default) limits
};
RunFlags flags;

/// The configuration with the command line's limits applied.
kinerr::RunConfig with_flags(kinerr::RunConfig config) {
  if (flags.max_memory_gb > 0.0) config.limits.max_memory_bytes = flags.max_memory_gb * 1e9;
  if (flags.max_seconds > 0.0) config.limits.max_seconds = flags.max_seconds;
  return config;
}

/// execute_run() with a progress bar on stderr as --progress asks.
kinerr::RunResult execute_with_progress(const kinerr::RunConfig& config) {
  kinerr_cli::ProgressBar bar(flags.progress, flags.progress == kinerr_cli::ProgressMode::never
                                                  ? kinerr::RunEstimate{}
                                                  : kinerr::estimate_run(config));
  return kinerr::execute_run(config, bar.callback());
}

constexpr int kExitBadInput = 2;
constexpr int kExitFailure = 1;

/// `kinerr paper`: the paper's Figures 2 and 3 and a table comparing the methods.
int run_paper(const std::filesystem::path& out_dir) {
  struct Case {
    double sigma2;
    const char* figure;
  };
  std::ostringstream table;
  table << std::fixed;
  table << "Paper section 4: 3 links, L = 1, theta0 = 30 deg, eq. 9 convention, M = 10, "
           "p_k = 0.2k (k = 1..300)\n"
           "Cartesian grid [-3.2, 3.2]^2, 160 x 160 cells; Fourier = point values at cell centres, "
           "brute force (60^3 quantile poses) and Monte Carlo (1e7) = cell averages; exact = the "
           "change-of-variables reference (se2/exact.hpp), compared as point values with Fourier "
           "and as cell averages (2 x 2 Gauss-Legendre per cell, an 8-point rule clipped to the "
           "support where a singular circle crosses it) with brute force and Monte Carlo\n\n";
  table << "sigma2  method        time [ms]   mass     most neg.   L1 vs brute  TV vs brute  L1 vs "
           "MC  L1 vs exact\n";
  nlohmann::json report;
  // The whole job is one output set, "paper": its manifest, written last, lists every file.
  kinerr::OutputSet set(out_dir, "paper");
  for (const Case c : {Case{0.1, "figure2"}, Case{0.3, "figure3"}}) {
    const kinerr::RunConfig config = with_flags(kinerr::paper_run_config(c.sigma2));
    const kinerr::RunResult result = execute_with_progress(config);
    // The paper's own resolution (M = 10, p_max = 60) is kept to reproduce its figures; what it
    // cannot resolve is said, as for any run.
    for (const auto& f : result.findings)
      std::cerr << "kinerr: " << kinerr::to_string(f.severity) << ": " << config.name << ": "
                << f.to_string() << "\n";
    kinerr::RunConfig written = config;
    written.outputs.png = false;  // the paper's own two-panel figure is drawn below
    kinerr::RunResult to_write = result;
    to_write.config = written;
    for (const std::string& file : kinerr::write_run_outputs(to_write, out_dir)) set.add(file);

    using kinerr::GridName;
    using kinerr::Method;
    const auto& fourier = result.densities.at(Method::fourier, GridName::cartesian);
    const auto& brute = result.densities.at(Method::brute_force, GridName::cartesian);
    const auto& mc = result.densities.at(Method::monte_carlo, GridName::cartesian);
    // The exact reference: point values on the grid, and cell averages (conventions §15) for the
    // comparisons with the histogram methods; both are timed.
    const auto exact_start = std::chrono::steady_clock::now();
    const kinerr::SE2ExactDensity exact_density(config.chain);
    const kinerr::GridDensity exact = exact_density.on_grid(fourier);
    const kinerr::GridDensity exact_cells = exact_density.cell_averages(fourier, 2);
    const double exact_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - exact_start).count();
    kinerr::DensityFigure figure;
    std::ostringstream title;
    title << "Marginal error density p(x, y), σ² = " << c.sigma2 << " (paper Fig. "
          << (c.sigma2 < 0.2 ? 2 : 3) << ")";
    figure.title = title.str();
    figure.panels = {{&fourier, "Fourier propagation (M = 10)"},
                     {&brute, "Brute force (60^3)"},
                     {&exact, "Exact (change of variables)"}};
    figure.circles = {{0.0, 0.0, 3.0, "workspace r = 3L"}};
    figure.colorbar_label = "p(x, y)";
    const auto png =
        out_dir / (std::string(c.figure) + "-sigma2-" + (c.sigma2 < 0.2 ? "0.1" : "0.3") + ".png");
    kinerr::write_density_figure(png, figure);
    set.add(png.filename().string());

    for (const Method kind : {Method::fourier, Method::brute_force, Method::monte_carlo}) {
      const std::string method = kinerr::to_string(kind);
      const auto& d = result.densities.at(kind, GridName::cartesian);
      table << std::setprecision(1) << std::setw(6) << c.sigma2 << "  " << std::left
            << std::setw(12) << method << std::right << std::setw(11) << std::setprecision(1)
            << result.seconds.at(method) * 1e3 << std::setw(10) << std::setprecision(4)
            << kinerr::total_mass(d) << std::setw(12) << std::setprecision(4)
            << kinerr::most_negative(d);
      if (method != "brute_force") {
        const double l1 = kinerr::l1_distance(d, brute);
        table << std::setw(13) << l1 << std::setw(13) << 0.5 * l1;
      } else {
        table << std::setw(13) << "-" << std::setw(13) << "-";
      }
      if (method != "monte_carlo")
        table << std::setw(10) << kinerr::l1_distance(d, mc);
      else
        table << std::setw(10) << "-";
      table << std::setw(13) << kinerr::l1_distance(d, method == "fourier" ? exact : exact_cells);
      table << "\n";
    }
    const double exact_vs_brute = kinerr::l1_distance(exact_cells, brute);
    table << std::setprecision(1) << std::setw(6) << c.sigma2 << "  " << std::left << std::setw(12)
          << "exact" << std::right << std::setw(11) << exact_seconds * 1e3 << std::setw(10)
          << std::setprecision(4) << kinerr::total_mass(exact) << std::setw(12)
          << kinerr::most_negative(exact) << std::setw(13) << exact_vs_brute << std::setw(13)
          << 0.5 * exact_vs_brute << std::setw(10) << kinerr::l1_distance(exact_cells, mc)
          << std::setw(13) << "-"
          << "\n";
    kinerr::write_density(out_dir / (config.name + "-exact-cartesian"), exact,
                          {{"run", config.name}, {"grid_name", "cartesian"}});
    set.add(config.name + "-exact-cartesian.npy");
    set.add(config.name + "-exact-cartesian.json");
    report[config.name] = {
        {"seconds", result.seconds},
        {"comparison", kinerr::compare_methods(result)},
        {"figure", png.filename().string()},
        {"exact",
         {{"seconds", exact_seconds},
          {"l1_fourier_point_values", kinerr::l1_distance(fourier, exact)},
          {"l1_brute_force_cell_averages", exact_vs_brute},
          {"l1_monte_carlo_cell_averages", kinerr::l1_distance(mc, exact_cells)}}}};
  }
  table << "\nFigures and densities written to " << out_dir.string() << "\n";
  kinerr::write_file_atomically(out_dir / "paper-report.json", report.dump(2) + "\n");
  set.add("paper-report.json");
  set.publish();
  std::cout << table.str();
  return 0;
}

/// --out must be a directory kinerr can write into. Checked before any computing, so that a long
/// run does not fail at its end; nothing is created here, so a refused run leaves nothing behind
/// (the outputs create the directory). @throws InvalidInput ("--out").
void prepare_output_directory(const std::filesystem::path& out_dir) {
  namespace fs = std::filesystem;
  if (out_dir.empty()) throw kinerr::InvalidInput("--out", "the path is empty");
  std::error_code ec;
  if (fs::exists(out_dir, ec) && !fs::is_directory(out_dir, ec))
    throw kinerr::InvalidInput("--out", "'" + out_dir.string() + "' exists and is not a directory");
  // The nearest existing ancestor must be a directory we may write into.
  fs::path existing = fs::absolute(out_dir, ec);
  while (!existing.empty() && !fs::exists(existing, ec) && existing != existing.parent_path())
    existing = existing.parent_path();
  if (!fs::is_directory(existing, ec))
    throw kinerr::InvalidInput("--out", "cannot create the directory '" + out_dir.string() +
                                            "': '" + existing.string() + "' is not a directory");
  if (::access(existing.c_str(), W_OK | X_OK) != 0)
    throw kinerr::InvalidInput("--out", "cannot write into '" + existing.string() + "'");
}

int run_config(const std::filesystem::path& config_path, const std::filesystem::path& out_dir) {
  if (kinerr::is_spatial_config_file(config_path)) {  // chain: {dh | poe | urdf}: SE(3)
    const kinerr::SpatialRunConfig spatial = kinerr::load_spatial_config(config_path);
    prepare_output_directory(out_dir);
    const kinerr::SpatialRunResult result = kinerr::execute_spatial_run(spatial);
    kinerr::write_spatial_outputs(result, out_dir);
    std::cout << kinerr::format_spatial_summary(result) << "outputs written to " << out_dir.string()
              << "\n";
    return 0;
  }
  const kinerr::RunConfig config = with_flags(kinerr::load_run_config(config_path));
  prepare_output_directory(out_dir);
  const kinerr::RunResult result = execute_with_progress(config);
  for (const auto& f : result.findings)
    std::cerr << "kinerr: " << kinerr::to_string(f.severity) << ": " << f.to_string() << "\n";
  kinerr::write_run_outputs(result, out_dir);
  std::cout << kinerr::format_summary(result) << "outputs written to " << out_dir.string() << "\n";
  if (result.refused()) {
    std::cerr
        << "kinerr: the Fourier results disagree with Monte Carlo (fourier.unresolved: error)\n";
    return kinerr::kExitDisagreement;
  }
  return 0;
}

/// `kinerr sweep` / `kinerr merge` (docs/scale-out.md): --shard I/N computes one shard; --shards N
/// computes the missing or unfinished shards of N and merges; neither: one pass, no shard files.
int run_sweep_command(const std::filesystem::path& config_path,
                      const std::filesystem::path& out_dir, const std::string& shard,
                      std::size_t shards, bool merge_only) {
  const kinerr::SweepConfig config = kinerr::load_sweep_config(config_path);
  prepare_output_directory(out_dir);
  const std::size_t poses = config.sweep.poses.size();
  kinerr_cli::ProgressBar bar(flags.progress, {});
  if (!shard.empty()) {
    const auto [index, count] = kinerr::parse_shard(shard);
    const auto range = kinerr::shard_range(poses, index, count);
    const auto path = kinerr::shard_path(out_dir, config, range);
    if (kinerr::read_finished_shard(path, config, range)) {
      std::cout << "shard " << shard << " already finished: " << path.string() << "\n";
      return 0;
    }
    kinerr::write_shard(path, config, range, kinerr::run_sweep(config, range, bar.callback()));
    std::cout << "shard " << shard << " (" << range.last - range.first << " poses) written to "
              << path.string() << "\n";
    return 0;
  }
  kinerr::SweepTable table;
  if (shards == 0 && !merge_only) {
    table = kinerr::run_sweep(config, kinerr::shard_range(poses, 1, 1), bar.callback());
  } else {
    if (shards == 0) throw kinerr::InvalidInput("--shards", "merge needs the shard count N");
    std::vector<kinerr::SweepTable> parts;
    for (std::size_t i = 1; i <= shards; ++i) {
      const auto range = kinerr::shard_range(poses, i, shards);
      const auto path = kinerr::shard_path(out_dir, config, range);
      auto part = kinerr::read_finished_shard(path, config, range);
      if (!part && merge_only)
        throw kinerr::InvalidInput("--shards", "shard " + std::to_string(i) + "/" +
                                                   std::to_string(shards) +
                                                   " is missing or unfinished: " + path.string());
      if (!part) {
        part = kinerr::run_sweep(config, range, bar.callback());
        kinerr::write_shard(path, config, range, *part);
      } else if (!merge_only) {
        std::cerr << "kinerr: reusing finished shard " << path.string() << "\n";
      }
      parts.push_back(std::move(*part));
    }
    table = kinerr::merge_tables(parts, poses);
  }
  kinerr::write_sweep_outputs(config, table, out_dir);
  const std::size_t worst = kinerr::worst_pose(config, table);
  std::cout << config.run.name << ": " << table.rows << " poses, worst pose " << worst
            << "; outputs written to " << out_dir.string() << "\n";
  return 0;
}

/// `kinerr allocate` (docs/allocation.md): exit 3 when the Monte Carlo certificate does not hold.
int run_allocate_command(const std::filesystem::path& config_path,
                         const std::filesystem::path& out_dir) {
  const kinerr::AllocateConfig config = kinerr::load_allocate_config(config_path);
  prepare_output_directory(out_dir);
  const kinerr::AllocationResult result = kinerr::allocate(config);
  kinerr::write_allocation_outputs(config, result, out_dir);
  std::cout << kinerr::format_allocation(config, result) << "outputs written to "
            << out_dir.string() << "\n";
  if (!result.certified()) {
    std::cerr << "kinerr: the allocation's Monte Carlo certificate does not hold\n";
    return kinerr::kExitDisagreement;
  }
  return 0;
}

/// `kinerr verify DIR [--name NAME]...`: 0 if every named set (default: every manifest in DIR)
/// is whole, 1 if one is unfinished or DIR holds no manifest.
int run_verify(const std::filesystem::path& directory, std::vector<std::string> names) {
  if (names.empty()) names = kinerr::find_output_sets(directory);
  if (names.empty()) {
    std::cout << directory.string() << ": no output-set manifest (no finished run)\n";
    return kExitFailure;
  }
  bool all = true;
  for (const std::string& name : names) {
    const kinerr::OutputSetCheck check = kinerr::check_output_set(directory, name);
    if (check.complete)
      std::cout << name << ": complete (" << check.files.size() << " files)\n";
    else
      std::cout << name << ": unfinished: " << check.problem << "\n";
    all = all && check.complete;
  }
  return all ? 0 : kExitFailure;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "kinerr: how joint errors of a serial arm accumulate at its end effector, as a "
      "probability density on SE(2) (Wang & Chirikjian's motion-group Fourier method)"};
  app.require_subcommand(1);
  std::filesystem::path out_dir = "out";
  std::filesystem::path config_path;

  auto* paper =
      app.add_subcommand("paper", "Reproduce the paper's Figures 2 and 3 with a comparison table");
  paper->add_option("--out", out_dir, "output directory")->capture_default_str();
  auto* run = app.add_subcommand("run", "Run a configuration file (YAML)");
  run->add_option("config", config_path, "configuration file")->required();
  run->add_option("--out", out_dir, "output directory")->capture_default_str();
  auto* sweep =
      app.add_subcommand("sweep", "Evaluate a configuration's queries over its sweep poses");
  auto* merge =
      app.add_subcommand("merge", "Join the finished shards of `kinerr sweep --shard I/N`");
  std::string shard;
  std::size_t shards = 0;
  for (CLI::App* sub : {sweep, merge}) {
    sub->add_option("config", config_path, "configuration file with a sweep section")->required();
    sub->add_option("--out", out_dir, "output directory (shards and results)")
        ->capture_default_str();
    sub->add_option("--shards", shards,
                    "N: run (sweep) or join (merge) shards 1..N, reusing finished ones");
  }
  sweep->add_option("--shard", shard, "I/N: compute only the I-th of N shards (1-based)")
      ->excludes("--shards");
  merge->get_option("--shards")->required();
  auto* allocate =
      app.add_subcommand("allocate", "Cheapest joint and link tolerances meeting a requirement");
  allocate->add_option("config", config_path, "configuration file with an allocate section")
      ->required();
  allocate->add_option("--out", out_dir, "output directory")->capture_default_str();
  auto* verify = app.add_subcommand(
      "verify", "Check that a directory's output sets are whole (their manifests)");
  std::filesystem::path verify_dir;
  std::vector<std::string> verify_names;
  verify->add_option("directory", verify_dir, "output directory")->required();
  verify->add_option("--name", verify_names,
                     "output set NAME (NAME-manifest.json); default: every one");
  std::string progress_mode = "auto";
  for (CLI::App* sub : {paper, run, sweep}) {
    sub->add_option("--progress", progress_mode,
                    "progress bars on stderr: auto (for tasks estimated or running beyond 2 s), "
                    "always, never")
        ->check(CLI::IsMember({"auto", "always", "never"}))
        ->capture_default_str();
    sub->add_option("--max-memory-gb", flags.max_memory_gb,
                    "refuse runs estimated to need more memory (default: limits.max_memory_gb, "
                    "else half the "
                    "physical memory)")
        ->check(CLI::PositiveNumber);
    sub->add_option("--max-seconds", flags.max_seconds,
                    "refuse runs estimated to take longer (default: limits.max_seconds, else 3600)")
        ->check(CLI::PositiveNumber);
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    if (argc >= 2 && argv[1][0] != '-' && std::string(argv[1]) != "paper" &&
        std::string(argv[1]) != "run" && std::string(argv[1]) != "sweep" &&
        std::string(argv[1]) != "merge" && std::string(argv[1]) != "verify" &&
        std::string(argv[1]) != "allocate") {
      // CLI11 would only say that a subcommand is required.
      std::cerr << "kinerr: " << one_line(std::string("unknown command '") + argv[1])
                << "' (expected: paper, run, sweep, merge, allocate, verify)\n";
      return kExitBadInput;
    }
    // One line, like every other bad input: CLI11's own report spans two.
    std::cerr << "kinerr: " << one_line(e.what())
              << " (kinerr --help lists the commands and options)\n";
    return kExitBadInput;
  }
  flags.progress = progress_mode == "always"  ? kinerr_cli::ProgressMode::always
                   : progress_mode == "never" ? kinerr_cli::ProgressMode::never
                                              : kinerr_cli::ProgressMode::automatic;
  try {
    if (*verify) return run_verify(verify_dir, verify_names);
    if (*paper) {
      prepare_output_directory(out_dir);
      return run_paper(out_dir);
    }
    if (*allocate) return run_allocate_command(config_path, out_dir);
    if (*sweep || *merge)
      return run_sweep_command(config_path, out_dir, shard, shards, bool(*merge));
    return run_config(config_path, out_dir);
  } catch (const kinerr::ConfigError& e) {
    std::cerr << "kinerr: " << one_line(e.what()) << "\n";
    return kExitBadInput;
  } catch (const kinerr::InvalidInput& e) {
    const bool about_the_file = !config_path.empty() && e.field() != "--out";
    std::cerr << "kinerr: "
              << one_line((about_the_file ? config_path.string() + ": " : "") + e.what()) << "\n";
    return kExitBadInput;
  } catch (const kinerr::ResourceLimit& e) {
    std::cerr << "kinerr: " << one_line(e.what()) << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "kinerr: error: " << one_line(e.what()) << "\n";
    return kExitFailure;
  }
}
