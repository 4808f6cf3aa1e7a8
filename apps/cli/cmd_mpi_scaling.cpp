// SPDX-License-Identifier: MIT
// `magex mpi-scaling`: the scaling figure of docs/distributed.md from the CSV that
// bench/mpi/scaling.sh measures (speed-up over one process against the number of ranks).
#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "magex/core/error.hpp"
#include "magex/core/files.hpp"
#include "magex/viz/plot.hpp"

namespace magex::cli {
namespace {

struct Options {
  std::string csv = "results/mpi-scaling/scaling.csv";
  std::string out = "docs/figures/mpi_scaling.png";
};

// scaling.csv: kind,ranks,wall_s,work,rate_per_s,speedup,...[,cpu_bound_speedup,...]; one
// series per kind and speed-up column.
void run(const Options& o) {
  std::istringstream in(read_file(o.csv));
  std::string line;
  std::getline(in, line);
  if (line.rfind("kind,ranks,wall_s,work,rate_per_s,speedup", 0) != 0) {
    throw InputError(o.csv, "expected the header 'kind,ranks,wall_s,work,rate_per_s,speedup,...'",
                     1);
  }
  std::vector<std::string> header;
  {
    std::stringstream fields(line);
    for (std::string cell; std::getline(fields, cell, ',');)
      header.push_back(cell);
  }
  const struct {
    std::string column;
    std::string label;
  } measures[] = {{"speedup", "wall time"}, {"cpu_bound_speedup", "largest rank CPU time"}};
  std::map<std::string, viz::Series> by_name;
  std::vector<std::string> order;
  double max_ranks = 1.0;
  int number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty())
      continue;
    std::vector<std::string> f;
    std::stringstream fields(line);
    for (std::string cell; std::getline(fields, cell, ',');)
      f.push_back(cell);
    if (f.size() < 6)
      throw InputError(o.csv, "expected at least 6 fields", number);
    for (const auto& m : measures) {
      std::size_t column = 0;
      while (column < header.size() && header[column] != m.column)
        ++column;
      if (column >= header.size() || column >= f.size() || f[column].empty())
        continue;
      double ranks = 0.0;
      double speedup = 0.0;
      try {
        ranks = std::stod(f[1]);
        speedup = std::stod(f[column]);
      } catch (const std::exception&) {
        throw InputError(o.csv, "ranks and " + m.column + " must be numbers", number);
      }
      const std::string name = f[0] + ", " + m.label;
      if (!by_name.count(name)) {
        order.push_back(name);
        by_name[name].name = name;
      }
      by_name[name].xs.push_back(ranks);
      by_name[name].ys.push_back(speedup);
      max_ranks = std::max(max_ranks, ranks);
    }
  }
  viz::LinePlot plot;
  plot.title = "magex over MPI ranks on one 2-core machine (speed-up over one process)";
  plot.x_label = "MPI ranks";
  plot.y_label = "speed-up";
  plot.y_includes_zero = true;
  for (const auto& name : order)
    plot.series.push_back(by_name[name]);
  viz::Series linear{"linear", {}, {}, std::nullopt};
  for (int r = 1; r <= static_cast<int>(max_ranks); ++r) {
    linear.xs.push_back(r);
    linear.ys.push_back(r);
  }
  plot.series.push_back(linear);
  plot.validate();
  viz::render_line_plot(o.out, plot);
  std::printf("wrote %s\n", o.out.c_str());
}

void add_command(CLI::App& parent) {
  auto o = std::make_shared<Options>();
  CLI::App* app = parent.add_subcommand(
      "mpi-scaling",
      "plot the MPI scaling measurements (bench/mpi/scaling.sh, docs/distributed.md)");
  app->add_option("--csv", o->csv, "measurements")->capture_default_str();
  app->add_option("--out", o->out, "PNG to write")->capture_default_str();
  app->callback([o] { run(*o); });
}

const CommandRegistrar registrar("mpi-scaling", add_command);

}  // namespace
}  // namespace magex::cli
