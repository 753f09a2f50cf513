// FactorGraph: the variables (owned here, in one place) and the factors that constrain them.
//
// Variables keep their ambient parameters in stable storage, so an Optimizer can hand Ceres pointers into it
// and the graph always holds the current estimate.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <unordered_map>
#include <utility>
#include <vector>

#include "strata/core/key.h"
#include "strata/graph/factor.h"

namespace strata {

// A factor's handle in its graph, given by add(): ids grow in the order factors are added and are never reused, so
// the graph's factor order is the order of their ids.
enum class FactorId : std::uint64_t {};

class FactorGraph {
 public:
  FactorGraph() = default;
  FactorGraph(const FactorGraph& other);
  FactorGraph& operator=(const FactorGraph& other);
  FactorGraph(FactorGraph&&) noexcept = default;  // the maps' nodes move with them: the indexes stay right
  FactorGraph& operator=(FactorGraph&&) noexcept = default;

  // Each throws InvalidArgument when the key is already present.
  void addPose2(Key key, const Pose2& value);
  void addPose3(Key key, const SE3& value);
  void addPlane3(Key key, const Plane3& value);
  void addScalar(Key key, double value);
  void addPoint3(Key key, const Vector3& value);

  bool contains(Key key) const { return variable_index_.count(key) > 0; }
  std::size_t variableCount() const { return variables_.size(); }
  std::vector<Key> keys() const;
  // Each throws InvalidArgument for an unknown key or a variable of another type.
  VariableType type(Key key) const;
  Pose2 pose2(Key key) const;
  SE3 pose3(Key key) const;
  Plane3 plane3(Key key) const;
  double scalar(Key key) const;
  Vector3 point3(Key key) const;
  void setPose2(Key key, const Pose2& value);
  void setPose3(Key key, const SE3& value);
  void setPlane3(Key key, const Plane3& value);
  void setScalar(Key key, double value);
  void setPoint3(Key key, const Vector3& value);

  // A constant variable is held at its value by the optimizer.
  void setConstant(Key key, bool constant = true);
  bool isConstant(Key key) const;
  // The variables that are not constant, in key order (kept as the flags change: a local optimization walks these,
  // not the whole graph).
  const std::set<Key>& freeKeys() const { return free_; }

  // Throws InvalidArgument when a key of the factor is missing or of the wrong type.
  FactorId add(std::shared_ptr<const Factor> factor);
  template <class FactorType, class... Args>
  FactorId emplace(Args&&... args) {
    return add(std::make_shared<const FactorType>(std::forward<Args>(args)...));
  }
  using FactorMap = std::map<FactorId, std::shared_ptr<const Factor>>;
  // Every factor by id, in the order they were added.
  const FactorMap& factors() const { return factors_; }
  std::size_t factorCount() const { return factors_.size(); }
  bool contains(FactorId id) const {
    const auto i = static_cast<std::uint64_t>(id);
    return i < factor_index_.size() && factor_index_[i] != nullptr;
  }
  // Throws InvalidArgument for an id that is not (or no longer) in the graph.
  const Factor& factor(FactorId id) const;
  // The factors on a variable, in id order (empty for an unknown key).
  const std::vector<FactorId>& factorsOf(Key key) const;

  // Removes one factor; throws InvalidArgument when it is not in the graph. The order of the others is kept.
  void remove(FactorId id);
  // Puts `factor` in the place of factor `id` (a revised weight, say): the same keys, variable types, residual
  // dimension and robust loss, or InvalidArgument. Factors are immutable; this is how one changes, and an Optimizer
  // mirroring the graph evaluates the new one from its next optimize().
  void replace(FactorId id, std::shared_ptr<const Factor> factor);
  // Removes a variable no factor uses; throws InvalidArgument when it is unknown or still constrained.
  void removeVariable(Key key);

  // What was removed or replaced, in order, for an Optimizer that mirrors the graph.
  struct Change {
    enum class Kind { RemoveFactor, ReplaceFactor, RemoveVariable };
    Kind kind = Kind::RemoveFactor;
    FactorId factor{};              // RemoveFactor, ReplaceFactor
    Key key = Key(Layer::Pose, 0);  // RemoveVariable
    double* parameters = nullptr;   // RemoveVariable: its storage, no longer valid
  };
  const std::vector<Change>& changes() const { return changes_; }

  // Sum over factors of rho(|r|^2) (|r|^2 without a robust loss): twice Ceres' cost.
  double objective() const;

  // Raw ambient parameters (see variable.h); pointers stay valid for the graph's lifetime.
  const double* parameters(Key key) const;
  double* mutableParameters(Key key);

 private:
  struct Variable {
    VariableType type;
    std::array<double, kMaxAmbientSize> x{};
    bool constant = false;
  };
  const Variable& variable(Key key) const;
  Variable& variable(Key key);
  const Variable& variableOfType(Key key, VariableType type) const;
  void insert(Key key, VariableType type, const double* x);
  void rebuildIndexes();

  std::map<Key, Variable> variables_;
  FactorMap factors_;
  // Lookups by key and by id in constant time (the maps keep the order; in a building's map they hold millions of
  // entries, and a keyframe looks up thousands).
  std::unordered_map<Key, Variable*> variable_index_;
  std::vector<const Factor*> factor_index_;  // by id; null once removed
  std::uint64_t next_factor_ = 0;
  std::set<Key> free_;                                         // the keys of the variables not constant
  std::unordered_map<Key, std::vector<FactorId>> factors_of_;  // the variable index, each list in id order
  std::vector<Change> changes_;
};

// |r|^2 of one factor (whitened, before its robust loss) at the graph's current values; infinite where it cannot be
// evaluated (a point behind a camera). The factor need not be in the graph, only its variables.
double factorSquaredError(const FactorGraph& graph, const Factor& factor);
// Evaluates rho(|r|^2) of one factor at the graph's current values.
double factorObjective(const FactorGraph& graph, const Factor& factor);

}  // namespace strata
