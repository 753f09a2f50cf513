#include "strata/graph/factor_graph.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "strata/core/errors.h"

namespace strata {

FactorGraph::FactorGraph(const FactorGraph& other)
    : variables_(other.variables_),
      factors_(other.factors_),
      next_factor_(other.next_factor_),
      free_(other.free_),
      factors_of_(other.factors_of_),
      changes_(other.changes_) {
  rebuildIndexes();
}

FactorGraph& FactorGraph::operator=(const FactorGraph& other) {
  if (this != &other) {
    FactorGraph copy(other);
    *this = std::move(copy);
  }
  return *this;
}

void FactorGraph::rebuildIndexes() {
  variable_index_.clear();
  for (auto& [key, v] : variables_) variable_index_.emplace(key, &v);
  factor_index_.assign(next_factor_, nullptr);
  for (const auto& [id, f] : factors_) factor_index_[static_cast<std::uint64_t>(id)] = f.get();
}

void FactorGraph::insert(Key key, VariableType type, const double* x) {
  if (contains(key)) throw InvalidArgument("variable " + key.toString() + " already exists");
  Variable v{type, {}, false};
  std::copy(x, x + ambientSize(type), v.x.begin());
  const auto it = variables_.emplace(key, v).first;
  variable_index_.emplace(key, &it->second);
  free_.insert(key);
}

void FactorGraph::addPose2(Key key, const Pose2& value) {
  double x[3];
  toParameters(value, x);
  insert(key, VariableType::Pose2, x);
}

void FactorGraph::addPose3(Key key, const SE3& value) {
  double x[7];
  toParameters(value, x);
  insert(key, VariableType::Pose3, x);
}

void FactorGraph::addPlane3(Key key, const Plane3& value) {
  double x[4];
  toParameters(value, x);
  insert(key, VariableType::Plane3, x);
}

void FactorGraph::addScalar(Key key, double value) { insert(key, VariableType::Scalar, &value); }

double FactorGraph::scalar(Key key) const { return variableOfType(key, VariableType::Scalar).x[0]; }

void FactorGraph::addPoint3(Key key, const Vector3& value) { insert(key, VariableType::Point3, value.data()); }

Vector3 FactorGraph::point3(Key key) const {
  return Eigen::Map<const Vector3>(variableOfType(key, VariableType::Point3).x.data());
}

void FactorGraph::setScalar(Key key, double value) {
  variableOfType(key, VariableType::Scalar);
  variable(key).x[0] = value;
}

void FactorGraph::setPoint3(Key key, const Vector3& value) {
  variableOfType(key, VariableType::Point3);
  std::copy(value.data(), value.data() + 3, variable(key).x.begin());
}

std::vector<Key> FactorGraph::keys() const {
  std::vector<Key> out;
  out.reserve(variables_.size());
  for (const auto& [key, v] : variables_) out.push_back(key);
  return out;
}

const FactorGraph::Variable& FactorGraph::variable(Key key) const {
  const auto it = variable_index_.find(key);
  if (it == variable_index_.end()) throw InvalidArgument("no variable " + key.toString() + " in the graph");
  return *it->second;
}

FactorGraph::Variable& FactorGraph::variable(Key key) {
  return const_cast<Variable&>(static_cast<const FactorGraph*>(this)->variable(key));
}

const FactorGraph::Variable& FactorGraph::variableOfType(Key key, VariableType type) const {
  const Variable& v = variable(key);
  if (v.type != type) {
    throw InvalidArgument("variable " + key.toString() + " is a " + toString(v.type) + ", not a " + toString(type));
  }
  return v;
}

VariableType FactorGraph::type(Key key) const { return variable(key).type; }

Pose2 FactorGraph::pose2(Key key) const {
  return pose2FromParameters(variableOfType(key, VariableType::Pose2).x.data());
}

SE3 FactorGraph::pose3(Key key) const { return pose3FromParameters(variableOfType(key, VariableType::Pose3).x.data()); }

Plane3 FactorGraph::plane3(Key key) const {
  return plane3FromParameters(variableOfType(key, VariableType::Plane3).x.data());
}

void FactorGraph::setPlane3(Key key, const Plane3& value) {
  variableOfType(key, VariableType::Plane3);
  toParameters(value, variable(key).x.data());
}

void FactorGraph::setPose2(Key key, const Pose2& value) {
  variableOfType(key, VariableType::Pose2);
  toParameters(value, variable(key).x.data());
}

void FactorGraph::setPose3(Key key, const SE3& value) {
  variableOfType(key, VariableType::Pose3);
  toParameters(value, variable(key).x.data());
}

void FactorGraph::setConstant(Key key, bool constant) {
  variable(key).constant = constant;
  if (constant) free_.erase(key);
  else free_.insert(key);
}

bool FactorGraph::isConstant(Key key) const { return variable(key).constant; }

const double* FactorGraph::parameters(Key key) const { return variable(key).x.data(); }

double* FactorGraph::mutableParameters(Key key) { return variable(key).x.data(); }

FactorId FactorGraph::add(std::shared_ptr<const Factor> factor) {
  if (!factor) throw InvalidArgument("null factor");
  const auto& keys = factor->keys();
  const auto& types = factor->variableTypes();
  for (std::size_t i = 0; i < keys.size(); ++i) variableOfType(keys[i], types[i]);
  const auto id = static_cast<FactorId>(next_factor_++);
  for (Key k : keys) {
    std::vector<FactorId>& on = factors_of_[k];
    if (on.empty() || on.back() != id) on.push_back(id);  // a key twice in one factor is listed once
  }
  factor_index_.push_back(factor.get());  // ids are consecutive: this is the id's place
  factors_.emplace(id, std::move(factor));
  return id;
}

const Factor& FactorGraph::factor(FactorId id) const {
  if (!contains(id)) {
    throw InvalidArgument("factor " + std::to_string(static_cast<std::uint64_t>(id)) + " is not in the graph");
  }
  return *factor_index_[static_cast<std::uint64_t>(id)];
}

const std::vector<FactorId>& FactorGraph::factorsOf(Key key) const {
  static const std::vector<FactorId> kNone;
  const auto it = factors_of_.find(key);
  return it == factors_of_.end() ? kNone : it->second;
}

void FactorGraph::remove(FactorId id) {
  const auto it = factors_.find(id);
  if (it == factors_.end()) throw InvalidArgument("remove: the factor is not in the graph");
  for (Key k : it->second->keys()) {
    const auto on = factors_of_.find(k);
    if (on == factors_of_.end()) continue;  // a key listed twice, already dropped
    std::vector<FactorId>& ids = on->second;
    const auto at = std::lower_bound(ids.begin(), ids.end(), id);
    if (at != ids.end() && *at == id) ids.erase(at);
    if (ids.empty()) factors_of_.erase(on);
  }
  factors_.erase(it);
  factor_index_[static_cast<std::uint64_t>(id)] = nullptr;
  Change c;
  c.kind = Change::Kind::RemoveFactor;
  c.factor = id;
  changes_.push_back(c);
}

void FactorGraph::replace(FactorId id, std::shared_ptr<const Factor> factor) {
  const auto it = factors_.find(id);
  if (it == factors_.end()) throw InvalidArgument("replace: the factor is not in the graph");
  if (!factor) throw InvalidArgument("replace: null factor");
  const Factor& old = *it->second;
  const bool same_loss = factor->loss().kind == old.loss().kind && factor->loss().scale == old.loss().scale;
  if (factor->keys() != old.keys() || factor->variableTypes() != old.variableTypes() ||
      factor->residualDimension() != old.residualDimension() || !same_loss) {
    throw InvalidArgument("replace: the new factor needs the same keys, variable types, residual size and loss");
  }
  factor_index_[static_cast<std::uint64_t>(id)] = factor.get();
  it->second = std::move(factor);
  Change c;
  c.kind = Change::Kind::ReplaceFactor;
  c.factor = id;
  changes_.push_back(c);
}

void FactorGraph::removeVariable(Key key) {
  Variable& v = variable(key);
  if (!factorsOf(key).empty()) throw InvalidArgument("cannot remove " + key.toString() + ": a factor still uses it");
  Change c;
  c.kind = Change::Kind::RemoveVariable;
  c.key = key;
  c.parameters = v.x.data();
  changes_.push_back(c);
  variable_index_.erase(key);
  variables_.erase(key);
  free_.erase(key);
}

namespace {

double applyLoss(const RobustLoss& loss, double squared_norm) {
  const double s2 = loss.scale * loss.scale;
  switch (loss.kind) {
    case RobustLoss::Kind::Huber:
      return squared_norm <= s2 ? squared_norm : 2.0 * loss.scale * std::sqrt(squared_norm) - s2;
    case RobustLoss::Kind::Cauchy: return s2 * std::log1p(squared_norm / s2);
    case RobustLoss::Kind::Dcs: return squared_norm <= s2 ? squared_norm : 3 * s2 - 4 * s2 * s2 / (s2 + squared_norm);
    case RobustLoss::Kind::None: break;
  }
  return squared_norm;
}

}  // namespace

double factorSquaredError(const FactorGraph& graph, const Factor& factor) {
  std::vector<const double*> values;
  for (Key key : factor.keys()) values.push_back(graph.parameters(key));
  std::vector<double> r(factor.residualDimension());
  if (!factor.evaluate(values.data(), r.data(), nullptr)) return std::numeric_limits<double>::infinity();
  double squared = 0;
  for (double v : r) squared += v * v;
  return squared;
}

double factorObjective(const FactorGraph& graph, const Factor& factor) {
  return applyLoss(factor.loss(), factorSquaredError(graph, factor));  // infinite stays infinite
}

double FactorGraph::objective() const {
  double total = 0;
  for (const auto& [id, f] : factors_) total += factorObjective(*this, *f);
  return total;
}

}  // namespace strata
