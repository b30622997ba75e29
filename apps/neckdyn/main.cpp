// neckdyn command line: run, check (docs/cli.md).
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "neckdyn/analysis/report.hpp"
#include "neckdyn/analysis/score.hpp"
#include "neckdyn/analysis/summarize.hpp"
#include "neckdyn/geometry/commands.hpp"
#include "neckdyn/neck/builder.hpp"
#include "neckdyn/run/run.hpp"

namespace {

// "NAME=VALUE" -> pair; CLI11 validates the presence of '='.
std::pair<std::string, std::string> split_assignment(const std::string& s) {
  const auto eq = s.find('=');
  return {s.substr(0, eq), s.substr(eq + 1)};
}

// LS-DYNA style: neckdyn i=DECK [ncpu=N] [o=DIR]. Returns true if argv was in that form.
bool parse_lsdyna_style(int argc, char** argv, neckdyn::RunConfig& cfg) {
  bool any = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto eq = a.find('=');
    if (eq == std::string::npos) return false;
    std::string key = a.substr(0, eq);
    for (char& c : key) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    const std::string val = a.substr(eq + 1);
    if (key == "i") {
      cfg.deck = val;
      any = true;
    } else if (key == "ncpu") {
      // LS-DYNA's negative ncpu (consistency) is the same here: results never depend on it.
      char* end = nullptr;
      errno = 0;
      const long n = std::strtol(val.c_str(), &end, 10);
      if (val.empty() || *end != '\0' || errno == ERANGE || n < -4096 || n > 4096)
        throw std::invalid_argument("ncpu=" + val + ": expected a whole number of threads");
      cfg.threads = static_cast<int>(std::labs(n));
    } else if (key == "o") {
      cfg.out_dir = val;
    } else {
      return false;
    }
  }
  return any;
}

// `neckdyn model build`: tables -> decks (docs/cli.md). --check compares instead of writing.
int model_build_command(const std::string& root, const std::string& out, bool check_only) {
  namespace nk = neckdyn::neck;
  try {
    const nk::GeneratedFiles g = nk::build_model(root);
    for (const std::string& line : g.report) std::printf("%s\n", line.c_str());
    if (check_only) {
      int differ = 0;
      for (const auto& [rel, text] : g.files) {
        const std::filesystem::path p = std::filesystem::path(out.empty() ? root : out) / rel;
        std::ifstream in(p, std::ios::binary);
        const std::string have((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        if (!in.good() && have.empty()) {
          std::printf("missing: %s\n", p.string().c_str());
          ++differ;
        } else if (have != text) {
          std::printf("differs: %s\n", p.string().c_str());
          ++differ;
        }
      }
      std::printf("%zu generated files, %d differ from %s\n", g.files.size(), differ,
                  (out.empty() ? root : out).c_str());
      return differ == 0 ? 0 : 1;
    }
    for (const std::string& p : nk::write_files(g, out.empty() ? root : out))
      std::printf("wrote %s\n", p.c_str());
    return 0;
  } catch (const nk::BuildError& e) {
    std::fprintf(stderr, "neckdyn model build: error: %s\n", e.what());
    return 2;
  }
}

int cli_main(int argc, char** argv) {
  neckdyn::RunConfig legacy;
  try {
    if (argc > 1 && parse_lsdyna_style(argc, argv, legacy)) return neckdyn::run_deck_command(legacy);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "neckdyn: error: %s\n", e.what());
    return 2;
  }

  CLI::App app{"neckdyn: explicit finite-element solver for head-neck impact biomechanics"};
  app.set_version_flag("--version", std::string(NECKDYN_VERSION));
  app.require_subcommand(1);

  neckdyn::RunConfig cfg;
  std::vector<std::string> sets;
  auto add_common = [&](CLI::App* sub) {
    sub->add_option("deck", cfg.deck, "LS-DYNA keyword deck (.k)")->required()->check(CLI::ExistingFile);
    sub->add_option("--set", sets, "override a *PARAMETER: NAME=VALUE (repeatable)")
        ->check([](const std::string& s) {
          return s.find('=') == std::string::npos || s.front() == '=' ? std::string("expected NAME=VALUE")
                                                                      : std::string();
        });
    sub->add_option("-j,--threads", cfg.threads, "OpenMP threads (default: all cores)")
        ->check(CLI::NonNegativeNumber);
    sub->add_flag("--explicit-damping", cfg.explicit_damping,
                  "integrate the damping of discrete elements on rigid bodies explicitly, as LS-DYNA "
                  "(default: semi-implicit, see docs/theory.md)");
  };

  CLI::App* run = app.add_subcommand("run", "run a deck and write its run folder");
  add_common(run);
  run->add_option("-o,--output", cfg.out_dir, "run folder (default: <deck stem>.out)");
  run->add_flag("-q,--quiet", cfg.quiet, "no progress lines");
  bool d3plot_double = false;
  double d3plot_mb = 1024.0;
  run->add_flag("--d3plot-double", d3plot_double, "write the d3plot family with 64-bit words (default: 32-bit)");
  run->add_option("--d3plot-max-mb", d3plot_mb, "d3plot family member size limit in MiB (default 1024)")
      ->check(CLI::PositiveNumber);
  run->add_option("--corridors", cfg.corridors,
                  "corridor CSV for report.html (time_ms,<channel>_mean,<channel>_sd,...; default: "
                  "the deck's $NECKDYN CORRIDORS, else none)");

  CLI::App* check = app.add_subcommand("check", "read and set up a deck only: counts, mass, step");
  add_common(check);

  CLI::App* model = app.add_subcommand("model", "the neck model: build its decks from the tables");
  model->require_subcommand(1);
  CLI::App* build = model->add_subcommand("build", "tables in meshes/ and materials/ -> include decks");
  std::string root = ".", out;
  bool check_only = false;
  build->add_option("--root", root, "project root holding meshes/ and materials/ (default: .)")
      ->check(CLI::ExistingDirectory);
  build->add_option("-o,--output", out, "write the decks under this folder instead of the root");
  build->add_flag("--check", check_only, "compare with the files on disk instead of writing (exit 1 if any differ)");

  neckdyn::analysis::ScoreConfig score_cfg;
  CLI::App* score =
      app.add_subcommand("score", "rate a run folder against volunteer corridors (ISO/TS 18571, Nij, NIC)");
  score->add_option("run_dir", score_cfg.run_dir, "run folder holding kinematics.csv")->required();
  score->add_option("--corridors", score_cfg.corridors, "corridor CSV: time_ms,<channel>_mean,<channel>_sd,...")
      ->required();
  score->add_option("--window", score_cfg.window, "time window T0:T1 in ms (default 0:200)");
  score->add_flag("--json", score_cfg.json, "print one JSON object instead of the text table");

  neckdyn::analysis::SummarizeConfig sum_cfg;
  CLI::App* summarize =
      app.add_subcommand("summarize", "one table row per run folder: parameters, status, peaks, ratings (sweeps)");
  summarize->add_option("run_dirs", sum_cfg.run_dirs, "run folders")->required();
  summarize->add_flag("--csv", sum_cfg.csv, "print CSV instead of the text table");
  summarize->add_option("--corridors", sum_cfg.corridors, "corridor CSV: adds ISO/TS 18571 R per channel");
  summarize->add_option("--window", sum_cfg.window, "time window T0:T1 in ms (default 0:200)");
  bool summarize_html = false;
  summarize->add_flag("--html", summarize_html,
                      "print one self-contained HTML report page for the runs instead of the table")
      ->excludes("--csv");

  // Geometry verbs (docs/cli.md, docs/geometry.md).
  namespace geo = neckdyn::geometry;
  CLI::App* surface = app.add_subcommand("surface", "closed triangle surfaces (STL, OBJ, PLY, OFF, glTF)");
  surface->require_subcommand(1);
  CLI::App* surface_info = surface->add_subcommand("info", "closed? volume, centroid, inertia, bounding box, defects");
  std::string info_path;
  bool info_json = false;
  surface_info->add_option("surface", info_path, "surface file")->required();
  surface_info->add_flag("--json", info_json, "print one JSON object");
  geo::MeshCommand mesh_cfg;
  CLI::App* mesh = app.add_subcommand("mesh", "hexahedra inside a closed surface -> LS-DYNA include (*NODE, *ELEMENT_SOLID)");
  mesh->add_option("surface", mesh_cfg.surface, "closed surface file")->required();
  mesh->add_option("--size", mesh_cfg.size, "target element size in the surface's units (default 3)");
  mesh->add_option("--pid", mesh_cfg.pid, "part id of the elements (default 1)")->check(CLI::PositiveNumber);
  mesh->add_option("--first-node", mesh_cfg.first_node, "first node id (default 1)")->check(CLI::PositiveNumber);
  mesh->add_option("--first-element", mesh_cfg.first_element, "first element id (default 1)")->check(CLI::PositiveNumber);
  mesh->add_option("--set-id", mesh_cfg.set_id, "also write a *SET_SOLID with this id")->check(CLI::PositiveNumber);
  mesh->add_option("--fill", mesh_cfg.fill, "keep a grid cell when N of its 8 sub-cells are inside (default 4)");
  mesh->add_option("--refine", mesh_cfg.refine, "retry at 0.8 x the size up to N times while targets are missed")
      ->check(CLI::NonNegativeNumber);
  mesh->add_flag("--strict", mesh_cfg.strict, "exit 1 when the quality targets are not met");
  mesh->add_option("-o,--output", mesh_cfg.output, "include file to write (.k)")->required();
  geo::ShellsCommand shells_cfg;
  CLI::App* shells = app.add_subcommand("shells", "closed bone surface -> decimated *MAT_RIGID *ELEMENT_SHELL include");
  shells->add_option("surface", shells_cfg.surface, "closed surface file")->required();
  shells->add_option("--triangles", shells_cfg.triangles, "target triangle count (default 2000)");
  shells->add_option("--pid", shells_cfg.pid, "part id (default 1; also section and material id)")->check(CLI::PositiveNumber);
  shells->add_option("--first-node", shells_cfg.first_node, "first node id (default 1)")->check(CLI::PositiveNumber);
  shells->add_option("--first-element", shells_cfg.first_element, "first element id (default 1)")->check(CLI::PositiveNumber);
  shells->add_option("--thickness", shells_cfg.thickness, "shell thickness (default 1)");
  shells->add_option("--density", shells_cfg.density, "*MAT_RIGID RO (default 1e-6)")->check(CLI::PositiveNumber);
  shells->add_option("--young", shells_cfg.young, "*MAT_RIGID E (default 1e4)")->check(CLI::PositiveNumber);
  shells->add_option("-o,--output", shells_cfg.output, "include file to write (.k)")->required();
  geo::ExportCommand export_cfg;
  CLI::App* export_cmd = app.add_subcommand("export", "run folder -> outer surfaces per frame (glTF binary or PLY, coloured)");
  export_cmd->add_option("run_dir", export_cfg.run_dir, "run folder holding results.pvd and vtu/")->required();
  export_cmd->add_option("--format", export_cfg.format, "glb or ply (default glb)")->check(CLI::IsMember({"glb", "ply"}));
  export_cmd->add_option("--field", export_cfg.field, "colour field (default max_principal_strain)");
  export_cmd->add_option("-o,--output", export_cfg.output, "folder for the frames (default RUN_DIR/export)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  if (build->parsed()) return model_build_command(root, out, check_only);
  if (score->parsed()) return neckdyn::analysis::score_command(score_cfg);
  if (summarize->parsed() && summarize_html) {
    try {
      neckdyn::analysis::ReportConfig rc{sum_cfg.run_dirs, sum_cfg.corridors, sum_cfg.window};
      std::fputs(neckdyn::analysis::report_html(rc).c_str(), stdout);
      return 0;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "neckdyn summarize: error: %s\n", e.what());
      return 2;
    }
  }
  if (summarize->parsed()) return neckdyn::analysis::summarize_command(sum_cfg);
  if (surface_info->parsed()) return geo::surface_info_command(info_path, info_json);
  if (mesh->parsed()) return geo::mesh_command(mesh_cfg);
  if (shells->parsed()) return geo::shells_command(shells_cfg);
  if (export_cmd->parsed()) return geo::export_command(export_cfg);
  for (const std::string& s : sets) cfg.overrides.push_back(split_assignment(s));
  cfg.d3plot.word_bytes = d3plot_double ? 8 : 4;
  cfg.d3plot.max_file_bytes = static_cast<std::uint64_t>(d3plot_mb * 1024.0 * 1024.0);
  if (run->parsed()) return neckdyn::run_deck_command(cfg);
  return neckdyn::check_deck_command(cfg);
}

}  // namespace

// Every verb handles its own errors; anything that still escapes (a file system error on an odd
// path, memory) ends here with a message and an exit code, never an abort.
int main(int argc, char** argv) {
  try {
    return cli_main(argc, argv);
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "neckdyn: error: out of memory\n");
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "neckdyn: error: %s\n", e.what());
    return 2;
  }
}
