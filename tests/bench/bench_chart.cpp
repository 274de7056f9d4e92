// Draws tests/bench/peers.py's rows as a bar chart (PLplot, PNG): for each piece of work, vkmarch's
// milliseconds beside the peer's, as bars on one scale per row (each row's longest bar fills it),
// with both figures written on the bars.
//   bench_chart ROWS.json OUT.png
#include <nlohmann/json.hpp>
#include <plplot/plstream.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: bench_chart ROWS.json OUT.png\n");
    return 1;
  }
  std::ifstream in(argv[1]);
  nlohmann::json doc = nlohmann::json::parse(in, nullptr, false);
  if (doc.is_discarded() || !doc.contains("rows")) {
    std::fprintf(stderr, "bench_chart: %s: not a peers.py table\n", argv[1]);
    return 1;
  }
  struct Row {
    std::string work, peer;
    double ours, theirs;
  };
  std::vector<Row> rows;
  if (!doc["rows"].is_array()) {
    std::fprintf(stderr, "bench_chart: %s: /rows: not an array\n", argv[1]);
    return 1;
  }
  for (const auto& r : doc["rows"]) {
    // Rows without a peer (peers.py's --json keeps them, with peer_ms null) have no bars to draw.
    if (!r.is_object() || !r.value("peer_ms", nlohmann::json()).is_number() || !r.value("vkmarch_ms", nlohmann::json()).is_number())
      continue;
    auto text = [&](const char* key) { return r.contains(key) && r[key].is_string() ? r[key].get<std::string>() : ""; };
    rows.push_back({text("work"), text("peer"), r["vkmarch_ms"].get<double>(), r["peer_ms"].get<double>()});
  }
  if (rows.empty()) {
    std::fprintf(stderr, "bench_chart: %s: no row with a peer\n", argv[1]);
    return 1;
  }
  auto pls = std::make_unique<plstream>();
  pls->sdev("pngcairo");
  pls->spause(false);
  pls->sfnam(argv[2]);
  pls->spage(0, 0, 1200, 120 + 90 * int(rows.size()), 0, 0);
  pls->scol0(0, 255, 255, 255);  // background
  pls->scol0(1, 0, 0, 0);        // ink
  pls->scol0(2, 220, 90, 30);    // vkmarch
  pls->scol0(3, 110, 110, 110);  // the peer
  pls->init();
  pls->col0(1);
  pls->schr(0, 0.75);
  const double n = double(rows.size());
  pls->adv(0);
  pls->vpor(0.38, 0.99, 0.08, 0.9);  // room left of it for the longest work label
  pls->wind(0, 1.7, 0, n);  // room right of the longest bar for its figures
  pls->box("b", 0, 0, "b", 0, 0);
  pls->lab("relative time (each row: its longer bar = 1; shorter is faster)", "",
           "vkmarch (orange) against the peer (grey), ms, one run");
  for (size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    double y = n - double(i) - 1, longest = std::max(r.ours, r.theirs);
    auto bar = [&](double value, double y0, int colour, const std::string& label) {
      double w = value / longest, xs[4] = {0, w, w, 0}, ys[4] = {y0, y0, y0 + 0.35, y0 + 0.35};
      pls->col0(colour);
      pls->fill(4, xs, ys);
      pls->col0(1);
      char text[160];
      std::snprintf(text, sizeof text, "%.1f  %s", value, label.c_str());
      pls->ptex(w + 0.01, y0 + 0.17, 1, 0, 0, text);
    };
    bar(r.ours, y + 0.5, 2, "vkmarch");
    bar(r.theirs, y + 0.1, 3, r.peer);
    pls->mtex("lv", 0.5, (y + 0.5) / n, 1.0, r.work.c_str());
  }
  return 0;
}
