// FactorGraph: the variables (owned here, in one place) and the factors that constrain them.
//
// Variables keep their ambient parameters in stable storage, so an Optimizer can hand Ceres pointers into it
// and the graph always holds the current estimate.
#pragma once

#include <array>
#include <map>
#include <memory>
#include <utility>
#include <vector>

#include "strata/core/key.h"
#include "strata/graph/factor.h"

namespace strata {

class FactorGraph {
 public:
  // Each throws InvalidArgument when the key is already present.
  void addPose2(Key key, const Pose2& value);
  void addPose3(Key key, const SE3& value);
  void addPlane3(Key key, const Plane3& value);
  void addScalar(Key key, double value);
  void addPoint3(Key key, const Vector3& value);

  bool contains(Key key) const { return variables_.count(key) > 0; }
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

  // Throws InvalidArgument when a key of the factor is missing or of the wrong type.
  void add(std::shared_ptr<const Factor> factor);
  template <class FactorType, class... Args>
  const FactorType& emplace(Args&&... args) {
    auto factor = std::make_shared<const FactorType>(std::forward<Args>(args)...);
    add(factor);
    return *factor;
  }
  const std::vector<std::shared_ptr<const Factor>>& factors() const { return factors_; }

  // Removes one factor (found by address); throws InvalidArgument when it is not in the graph. The order of the
  // other factors is kept. Linear in the number of factors: meant for revised hypotheses (a room re-detected), not
  // for every keyframe.
  void remove(const Factor* factor);
  // Removes a variable no factor uses; throws InvalidArgument when it is unknown or still constrained.
  void removeVariable(Key key);

  // What was removed, in order, for an Optimizer that mirrors the graph. A factor's `index` is its position in
  // factors() just before it was removed.
  struct Removal {
    const Factor* factor = nullptr;  // null for a variable
    std::size_t index = 0;
    Key key = Key(Layer::Pose, 0);
    double* parameters = nullptr;  // of a removed variable; no longer valid storage
  };
  const std::vector<Removal>& removals() const { return removals_; }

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

  std::map<Key, Variable> variables_;
  std::vector<std::shared_ptr<const Factor>> factors_;
  std::vector<Removal> removals_;
};

// |r|^2 of one factor (whitened, before its robust loss) at the graph's current values; infinite where it cannot be
// evaluated (a point behind a camera). The factor need not be in the graph, only its variables.
double factorSquaredError(const FactorGraph& graph, const Factor& factor);
// Evaluates rho(|r|^2) of one factor at the graph's current values.
double factorObjective(const FactorGraph& graph, const Factor& factor);

}  // namespace strata
