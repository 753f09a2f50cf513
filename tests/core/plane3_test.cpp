#include "strata/core/plane3.h"

#include <gtest/gtest.h>

#include "strata/core/errors.h"

namespace strata {

TEST(Plane3, NormalizesAndMeasuresSignedDistance) {
  const Plane3 p(Vector3(0, 0, 2), -4);  // z = 2
  EXPECT_TRUE(p.normal().isApprox(Vector3(0, 0, 1)));
  EXPECT_DOUBLE_EQ(p.distance(), -2);
  EXPECT_DOUBLE_EQ(p.signedDistance(Vector3(5, 5, 3)), 1);
  EXPECT_THROW(Plane3(Vector3::Zero(), 1), InvalidArgument);
}

TEST(Plane3, CanonicalSignHasPositiveDistance) {
  const Plane3 p(Vector3(0, 0, 1), -2);
  const Plane3 c = p.canonical();
  EXPECT_GT(c.distance(), 0);
  EXPECT_TRUE(c.normal().isApprox(Vector3(0, 0, -1)));
  EXPECT_TRUE(p.isApprox(Plane3(-p.normal(), -p.distance())));
  EXPECT_TRUE(Plane3(Vector3(-1, 0, 0), 0).canonical().normal().isApprox(Vector3(1, 0, 0)));
}

TEST(Plane3, TransformKeepsPointsOnThePlane) {
  const Plane3 local = Plane3::fromPointNormal(Vector3(1, 2, 3), Vector3(0.2, -0.5, 1));
  const SE3 T(SO3::exp(Vector3(0.3, 0.1, -0.6)), Vector3(4, -1, 2));
  const Plane3 world = local.transformedBy(T);
  const Vector3 along = Vector3(0.2, -0.5, 1).cross(Vector3(1, 0, 0));
  for (const Vector3& p : {Vector3(1, 2, 3), Vector3(Vector3(1, 2, 3) + along)}) {
    EXPECT_NEAR(world.signedDistance(T * p), 0, 1e-12);
  }
}

TEST(Plane3, RetractAndLocalCoordinatesAreInverse) {
  const Plane3 p(Vector3(0.3, -0.2, 0.9), 1.5);
  const Vector3 delta(0.05, -0.02, 0.3);
  const Plane3 q = p.retract(delta);
  EXPECT_NEAR(q.normal().norm(), 1, 1e-15);
  EXPECT_TRUE(p.localCoordinates(q).isApprox(delta, 1e-12));
  EXPECT_TRUE(p.retract(Vector3::Zero()).isApprox(p));
}

}  // namespace strata
