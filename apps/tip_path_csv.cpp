#include "tip_path_csv.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

#include "rig_config.hpp"
#include "softgrip/control/reference.hpp"

namespace softgrip::apps {

namespace {
std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, ',')) {
    const auto a = f.find_first_not_of(" \t\r"), b = f.find_last_not_of(" \t\r");
    out.push_back(a == std::string::npos ? "" : f.substr(a, b - a + 1));
  }
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}
}  // namespace

std::shared_ptr<TipReferenceGenerator> loadTipPathCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the tip path file");
  std::string line;
  if (!std::getline(in, line)) throw ConfigError(path + ":1: empty file, expected a header row with t, x, y");
  const std::vector<std::string> head = fields(line);
  int col[3] = {-1, -1, -1};
  const char* names[3] = {"t", "x", "y"};
  for (int k = 0; k < 3; ++k) {
    for (std::size_t j = 0; j < head.size(); ++j)
      if (head[j] == names[k]) col[k] = static_cast<int>(j);
    if (col[k] < 0) throw ConfigError(path + ":1: no column '" + names[k] + "' in the header '" + line + "'");
  }
  std::vector<double> t, x, y;
  for (int ln = 2; std::getline(in, line); ++ln) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;  // blank (e.g. at the end)
    const std::vector<std::string> f = fields(line);
    if (f.size() != head.size())
      throw ConfigError(path + ":" + std::to_string(ln) + ": " + std::to_string(f.size()) + " fields, expected " +
                        std::to_string(head.size()) + " as in the header");
    double v[3];
    for (int k = 0; k < 3; ++k) {
      const std::string& s = f[col[k]];
      std::size_t used = 0;
      bool ok = !s.empty();
      try {
        if (ok) v[k] = std::stod(s, &used);
      } catch (const std::exception&) {
        ok = false;
      }
      if (!ok || used != s.size() || !std::isfinite(v[k]))
        throw ConfigError(path + ":" + std::to_string(ln) + ":" + std::to_string(col[k] + 1) + ": '" + s +
                          "' is not a finite number (column '" + names[k] + "')");
    }
    if (!t.empty() && !(v[0] > t.back()))
      throw ConfigError(path + ":" + std::to_string(ln) + ":" + std::to_string(col[0] + 1) +
                        ": t must increase strictly (column 't')");
    t.push_back(v[0]), x.push_back(v[1]), y.push_back(v[2]);
  }
  if (t.size() < 2) throw ConfigError(path + ": a tip path needs at least 2 samples, found " + std::to_string(t.size()));
  Eigen::VectorXd tv = Eigen::Map<Eigen::VectorXd>(t.data(), Eigen::Index(t.size()));
  Eigen::MatrixXd xy(Eigen::Index(t.size()), 2);
  for (std::size_t k = 0; k < t.size(); ++k) xy(Eigen::Index(k), 0) = x[k], xy(Eigen::Index(k), 1) = y[k];
  return std::make_shared<TipCurveReference>(std::make_shared<SplineReference2>(tv, xy));
}

}  // namespace softgrip::apps
