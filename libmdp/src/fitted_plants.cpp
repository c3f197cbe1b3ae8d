// Plants drawn from a calibration (plant_variation.hpp: `plant_variation: {from_fit: fit.json}`):
// reads `mdp fit`'s fit.json (JSON is YAML, so yaml-cpp reads it with line numbers) and factors
// its covariance.
#include <cmath>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>
#include <Eigen/Cholesky>

#include "mdp/error.hpp"
#include "mdp/plant_variation.hpp"

namespace mdp {
namespace {

/// Reads fit.json's fields, each error at its FILE:LINE:COL.
class FitFile {
 public:
  explicit FitFile(const std::filesystem::path& file) : file_(file.string()) {
    try {
      root_ = YAML::LoadFile(file_);
    } catch (const YAML::Exception& e) {
      throw ConfigError(
          fmt::format("{}:{}:{}: not a readable fit.json: {}", file_, e.mark.line + 1, e.mark.column + 1, e.msg));
    }
    if (!root_.IsMap()) fail(root_, "fit.json", "expected the JSON object `mdp fit` writes");
  }

  [[noreturn]] void fail(const YAML::Node& at, const std::string& field, const std::string& msg) const {
    const auto m = at.Mark();
    throw ConfigError(fmt::format("{}:{}:{}: {}: {}", file_, m.line + 1, m.column + 1, field, msg));
  }

  YAML::Node field(const YAML::Node& map, const std::string& key, const std::string& path) const {
    const YAML::Node n = map[key];
    if (!n.IsDefined()) fail(map, path, fmt::format("has no '{}'", key));
    return n;
  }

  double number(const YAML::Node& n, const std::string& path) const {
    try {
      if (n.IsScalar())
        if (const double v = n.as<double>(); std::isfinite(v)) return v;
    } catch (const YAML::Exception&) {}
    fail(n, path, "expected a finite number");
  }

  const YAML::Node& root() const { return root_; }
  const std::string& name() const { return file_; }

 private:
  std::string file_;
  YAML::Node root_;
};

PlantVariation read_parameter(const FitFile& f, const YAML::Node& p, std::size_t i, const std::string& where) {
  const std::string path = fmt::format("parameters.{}", i);
  if (!p.IsMap()) f.fail(p, path, "expected a parameter object");
  const auto key_node = f.field(p, "key", path);
  const std::string key = key_node.as<std::string>();
  if (key.rfind("transition.", 0) != 0)
    f.fail(key_node, path + ".key",
           fmt::format("'{}' is not a key of the transition: plants vary the transition only", key));
  const auto det = f.field(p, "determined", path);
  if (!det.IsScalar() || det.Scalar() != "true")
    f.fail(det, path + ".determined",
           fmt::format("'{}' is not determined by the fitted logs: there is no distribution to draw its plants "
                       "from (fix it, or fit it on runs that determine it)",
                       key));
  PlantVariation v;
  v.key = key.substr(11);
  v.where = where;
  v.family = PlantVariation::Family::fitted;
  v.estimate = f.number(f.field(p, "estimate", path), path + ".estimate");
  const auto scale = f.field(p, "scale", path);
  if (scale.Scalar() != "log" && scale.Scalar() != "linear") f.fail(scale, path + ".scale", "expected log or linear");
  v.log_scale = scale.Scalar() == "log";
  const auto bounds = f.field(p, "bounds", path);
  if (!bounds.IsSequence() || bounds.size() != 2) f.fail(bounds, path + ".bounds", "expected [min, max]");
  v.min = f.number(bounds[0], path + ".bounds.0");
  v.max = f.number(bounds[1], path + ".bounds.1");
  if (!(v.min <= v.estimate && v.estimate <= v.max))
    f.fail(bounds, path + ".bounds", fmt::format("the estimate {} lies outside them", v.estimate));
  return v;
}

}  // namespace

std::vector<PlantVariation> fitted_plant_variation(const std::filesystem::path& fit_json, const std::string& where) {
  const FitFile f(fit_json);
  const auto params = f.field(f.root(), "parameters", "fit.json");
  if (!params.IsSequence() || params.size() == 0) f.fail(params, "parameters", "expected a non-empty list");
  std::vector<PlantVariation> out;
  for (std::size_t i = 0; i < params.size(); ++i) out.push_back(read_parameter(f, params[i], i, where));
  const auto n = static_cast<Eigen::Index>(out.size());
  const auto cov = f.field(f.root(), "covariance", "fit.json");
  if (!cov.IsSequence() || cov.size() != out.size())
    f.fail(cov, "covariance", fmt::format("expected {} rows, one per parameter", out.size()));
  Eigen::MatrixXd c(n, n);
  for (Eigen::Index a = 0; a < n; ++a) {
    const auto row = cov[static_cast<std::size_t>(a)];
    if (!row.IsSequence() || row.size() != out.size())
      f.fail(row, fmt::format("covariance.{}", a), fmt::format("expected {} numbers", out.size()));
    for (Eigen::Index b = 0; b < n; ++b)
      c(a, b) = f.number(row[static_cast<std::size_t>(b)], fmt::format("covariance.{}.{}", a, b));
  }
  for (Eigen::Index a = 0; a < n; ++a)
    for (Eigen::Index b = 0; b < a; ++b)
      if (std::abs(c(a, b) - c(b, a)) > 1e-9 * std::sqrt(std::abs(c(a, a) * c(b, b))))
        f.fail(cov, fmt::format("covariance.{}.{}", a, b), "is not symmetric");
  const Eigen::LLT<Eigen::MatrixXd> llt(c);
  if (llt.info() != Eigen::Success)
    f.fail(cov, "covariance", "is not positive definite (the fit cannot separate some parameters: see its warnings)");
  const Eigen::MatrixXd L = llt.matrixL();
  for (Eigen::Index a = 0; a < n; ++a)
    for (Eigen::Index b = 0; b <= a; ++b) out[static_cast<std::size_t>(a)].loading.push_back(L(a, b));
  return out;
}

}  // namespace mdp
