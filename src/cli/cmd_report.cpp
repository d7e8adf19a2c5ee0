// robotune report: the seed pipeline's figures and an index.html that shows them.

#include <iostream>
#include <memory>

#include "common.hpp"
#include "robotune/io/output_folder.hpp"
#include "robotune/report/chain_report.hpp"
#include "robotune/report/report.hpp"

namespace robotune::cli {
namespace {

struct ReportOptions {
  std::string problem, out = "report";
  bool json = false;
};

int run_report(const ReportOptions& o) {
  const Problem problem = load_problem_option(o.problem, true);
  ReportSettings settings;
  if (stderr_is_terminal())
    settings.progress = [](const std::string& s) { std::cerr << "robotune report: " << s << "..." << std::endl; };
  OutputFolder out(o.out, "report");  // writable and locked before the work; all or nothing
  ReportResult r;
  if (problem.robot.file) {  // any chain: the main job's files and their figures for N joints
    ChainReportResult c = write_chain_report(problem, out.staging_dir(), settings.progress);
    r.figures = std::move(c.figures);
    r.index = c.index;
  } else {
    r = write_report(problem, out.staging_dir(), settings);
  }
  r.index = out.published(r.index);
  for (Figure& f : r.figures)
    for (std::string& file : f.files) file = out.published(file);
  out.commit();  // throws Interrupted (nothing written) after a stop request
  if (o.json) {
    nlohmann::json j;
    j["index"] = r.index;
    j["figures"] = nlohmann::json::array();
    for (const Figure& f : r.figures) j["figures"].push_back({{"name", f.name}, {"files", f.files}, {"caption", f.caption}});
    print_json(j);
  } else {
    std::cout << "wrote " << r.figures.size() << " figures (PNG and SVG) and " << r.index << "\n";
  }
  return kExitOk;
}

}  // namespace

void register_report(CLI::App& app) {
  auto o = std::make_shared<ReportOptions>();
  CLI::App* sub = app.add_subcommand(
      "report",
      "Run the seed pipeline (plan, CLIK, the three control cases, identification, tuning\n"
      "with several optimizers, 1-D cost sweeps) and write its figures through gnuplot (PNG\n"
      "and SVG) and an index.html that shows every figure with a caption and the metrics.\n"
      "On a robot file: the main job (the problem's tuning), its files, and figures for N joints.");
  sub->add_option("--problem", o->problem, "problem file (default: the embedded seed)");
  sub->add_option("--out", o->out, "output folder (created if missing)")->capture_default_str();
  sub->add_flag("--json", o->json, "print the list of figures as JSON");
  sub->callback([o] {
    const int rc = run_report(*o);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace robotune::cli
