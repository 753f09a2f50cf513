#include "strata/semantics/plane_extractor.h"

#include <pcl/ModelCoefficients.h>
#include <pcl/console/print.h>
#include <pcl/filters/extract_indices.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "strata/core/angles.h"

namespace strata {
namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

// The mean of some of a cloud's points and the eigen-decomposition of their covariance (axes by increasing spread).
struct Spread {
  Vector3 mean = Vector3::Zero();
  Eigen::SelfAdjointEigenSolver<Matrix3> axes;
};

Spread spreadOf(const Cloud& cloud, const std::vector<int>& indices) {
  Spread s;
  for (int i : indices) s.mean += cloud[i].getVector3fMap().cast<double>();
  s.mean /= static_cast<double>(indices.size());
  Matrix3 scatter = Matrix3::Zero();
  for (int i : indices) {
    const Vector3 d = cloud[i].getVector3fMap().cast<double>() - s.mean;
    scatter += d * d.transpose();
  }
  s.axes.compute(scatter / static_cast<double>(indices.size()));
  return s;
}

// Least-squares plane through the inliers (PCA), oriented towards the sensor, with its measurement information.
PlaneObservation fit(const Cloud& cloud, const std::vector<int>& inliers, const PlaneExtractorOptions& o) {
  PlaneObservation obs;
  obs.inliers = static_cast<int>(inliers.size());
  obs.extent_min = Vector3::Constant(1e300);
  obs.extent_max = -obs.extent_min;
  for (int i : inliers) {
    const Vector3 p = cloud[i].getVector3fMap().cast<double>();
    obs.extent_min = obs.extent_min.cwiseMin(p);
    obs.extent_max = obs.extent_max.cwiseMax(p);
  }
  const Spread spread_of_inliers = spreadOf(cloud, inliers);
  const Vector3& mean = spread_of_inliers.mean;
  const auto& eig = spread_of_inliers.axes;
  const double n = static_cast<double>(inliers.size());
  Vector3 normal = eig.eigenvectors().col(0);
  if (normal.dot(-mean) < 0) normal = -normal;  // towards the sensor at the origin
  obs.plane = Plane3(normal, -normal.dot(mean));
  obs.centroid = mean;
  const double sigma = std::max(o.min_sigma, std::sqrt(std::max(eig.eigenvalues()(0), 0.0)));
  const double effective = std::min<double>(n, o.max_effective_points);
  // Tilt of the normal: sigma / (spread along the narrower in-plane axis), d: sigma, both over sqrt(effective).
  const double spread = std::sqrt(std::max(eig.eigenvalues()(1), 1e-6));
  const double tilt_info = effective * spread * spread / (sigma * sigma), d_info = effective / (sigma * sigma);
  obs.information = Vector3(tilt_info, tilt_info, d_info).asDiagonal();
  const std::size_t stride = std::max<std::size_t>(1, inliers.size() / std::max(1, o.max_sample));
  for (std::size_t i = 0; i < inliers.size(); i += stride)
    obs.sample.push_back(cloud[inliers[i]].getVector3fMap().cast<double>());
  return obs;
}

// The largest connected part of a candidate's inliers, if it is a surface: a RANSAC plane can also collect strips
// of other surfaces it cuts (the floor's lidar rings along a wall line, a ceiling strip above it). Connectivity is
// taken on a grid in the plane's coordinates with cells of cluster_tolerance (8-neighbourhoods), which is linear
// in the points, where a radius search with a large radius is not.
std::vector<int> largestPatch(const Cloud& cloud, const std::vector<int>& inliers, const Vector3& normal,
                              const PlaneExtractorOptions& o) {
  const Eigen::Matrix<double, 3, 2> B = Plane3(normal, 0.0).tangentBasis();
  const double cell = o.cluster_tolerance;
  std::unordered_map<std::int64_t, std::vector<int>> cells;
  auto key = [](std::int64_t i, std::int64_t j) {  // shifted as unsigned: a negative value may not be shifted
    return static_cast<std::int64_t>((static_cast<std::uint64_t>(i) << 32) ^
                                     (static_cast<std::uint64_t>(j) & 0xffffffff));
  };
  for (int index : inliers) {
    const Eigen::Vector2d uv = B.transpose() * cloud[index].getVector3fMap().cast<double>();
    cells[key(static_cast<std::int64_t>(std::floor(uv.x() / cell)),
              static_cast<std::int64_t>(std::floor(uv.y() / cell)))]
        .push_back(index);
  }
  // Breadth-first over occupied cells; the component with the most points wins.
  std::unordered_map<std::int64_t, int> component;
  std::vector<int> best;
  for (const auto& [start, unused] : cells) {
    if (component.count(start)) continue;
    const int id = static_cast<int>(component.size());
    std::vector<int> points;
    std::vector<std::int64_t> queue{start};
    component[start] = id;
    while (!queue.empty()) {
      const std::int64_t c = queue.back();
      queue.pop_back();
      const auto& members = cells[c];
      points.insert(points.end(), members.begin(), members.end());
      const std::int64_t ci = c >> 32, cj = static_cast<std::int32_t>(c & 0xffffffff);
      for (int di = -1; di <= 1; ++di) {
        for (int dj = -1; dj <= 1; ++dj) {
          const std::int64_t n = key(ci + di, cj + dj);
          if (cells.count(n) && !component.count(n)) {
            component[n] = id;
            queue.push_back(n);
          }
        }
      }
    }
    if (points.size() > best.size()) best = std::move(points);
  }
  if (best.empty()) return {};
  // A surface spreads in two directions; a strip (a line of points within the band) does not.
  const Spread spread = spreadOf(cloud, best);
  if (std::sqrt(std::max(spread.axes.eigenvalues()(1), 0.0)) < o.min_patch_width / std::sqrt(12.0)) return {};
  std::sort(best.begin(), best.end());  // a deterministic order, whatever the hash map's
  return best;
}

// Whether most of a patch's points lie on surfaces of their own that face elsewhere: the patch is then pieces of
// the other surfaces a RANSAC band crosses (the lidar rings on many walls at one height make a level "plane"), not
// a plane. A point's own surface is the PCA of its neighbours in the whole scan; a neighbourhood that is a line
// (one lidar ring on a floor) or a blob (a corner) shows no surface, and such points do not count against the
// patch (a floor's points are mostly lone rings). Judging the patch whole, not point by point, keeps a real plane
// whose edge points' neighbourhoods reach a wall.
bool facesElsewhere(const Cloud& cloud, const std::vector<int>& patch, const Vector3& normal, const Cloud& scan,
                    const pcl::KdTreeFLANN<pcl::PointXYZ>& tree, const PlaneExtractorOptions& o) {
  // A surface spreads in two directions (second axis at least a quarter of the first) and is thin (its normal
  // axis at most half the second); both are shape ratios, independent of the scene's scale.
  constexpr double kMinSecondAxis = 0.25, kMaxThickness = 0.5;
  constexpr std::size_t kMaxChecked = 100;  // spread over the patch: enough for a majority
  const double cos_agree = std::cos(deg2rad(o.surface_angle_deg));
  const std::size_t stride = std::max<std::size_t>(1, patch.size() / kMaxChecked);
  std::vector<int> neighbours;
  std::vector<float> distances;
  int checked = 0, elsewhere = 0;
  for (std::size_t i = 0; i < patch.size(); i += stride, ++checked) {
    if (tree.radiusSearch(cloud[patch[i]], o.surface_radius, neighbours, distances) < 4) continue;
    const Spread surface = spreadOf(scan, neighbours);
    const Vector3 l = surface.axes.eigenvalues().cwiseMax(0.0).cwiseSqrt();
    if (l(1) < kMinSecondAxis * l(2) || l(0) > kMaxThickness * l(1)) continue;
    if (std::abs(surface.axes.eigenvectors().col(0).dot(normal)) < cos_agree) ++elsewhere;
  }
  return 2 * elsewhere > checked;
}

}  // namespace

std::vector<PlaneObservation> extractPlanes(const std::vector<Eigen::Vector3f>& points, const PlaneExtractorOptions& o,
                                            PlaneExtractionReport* report) {
  // PCL reports degenerate RANSAC samples on the console; they are expected and handled here.
  static const bool quiet = [] {
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
    return true;
  }();
  (void)quiet;
  PlaneExtractionReport r;
  r.input_points = points.size();
  Cloud::Ptr cloud(new Cloud);
  cloud->reserve(points.size());
  for (const Eigen::Vector3f& p : points) {
    if (!p.allFinite()) {
      ++r.invalid_points;
      continue;
    }
    cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  }
  if (o.voxel_size > 0 && !cloud->empty()) {
    Cloud::Ptr filtered(new Cloud);
    pcl::VoxelGrid<pcl::PointXYZ> grid;
    grid.setInputCloud(cloud);
    const float v = static_cast<float>(o.voxel_size);
    grid.setLeafSize(v, v, v);
    grid.filter(*filtered);
    cloud = filtered;
  }
  r.used_points = cloud->size();
  // Every point's own surface is judged in the whole scan, also once earlier candidates have taken their inliers.
  const Cloud::ConstPtr scan = cloud;
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  if (o.surface_radius > 0 && !scan->empty()) tree.setInputCloud(scan);
  std::vector<PlaneObservation> out;
  pcl::SACSegmentation<pcl::PointXYZ> seg;
  seg.setOptimizeCoefficients(false);  // refined below by our own least squares
  seg.setModelType(pcl::SACMODEL_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setDistanceThreshold(o.distance_threshold);
  seg.setMaxIterations(o.ransac_iterations);
  pcl::ExtractIndices<pcl::PointXYZ> extract;
  // Every candidate's inliers leave the cloud, accepted or not, so the search always ends.
  for (int attempt = 0; attempt < 2 * o.max_planes && static_cast<int>(out.size()) < o.max_planes &&
                        static_cast<int>(cloud->size()) >= o.min_inliers;
       ++attempt) {
    pcl::PointIndices::Ptr inliers(new pcl::PointIndices);
    pcl::ModelCoefficients coefficients;
    seg.setInputCloud(cloud);
    seg.segment(*inliers, coefficients);
    if (static_cast<int>(inliers->indices.size()) < o.min_inliers) break;
    if (coefficients.values.size() < 4) break;
    const Vector3 normal(coefficients.values[0], coefficients.values[1], coefficients.values[2]);
    const std::vector<int> patch =
        normal.norm() > 0 ? largestPatch(*cloud, inliers->indices, normal, o) : std::vector<int>{};
    if (static_cast<int>(patch.size()) >= o.min_inliers &&
        !(o.surface_radius > 0 && facesElsewhere(*cloud, patch, normal.normalized(), *scan, tree, o))) {
      PlaneObservation obs = fit(*cloud, patch, o);
      if (obs.inliers > 0) out.push_back(obs);
    }
    Cloud::Ptr rest(new Cloud);
    extract.setInputCloud(cloud);
    extract.setIndices(inliers);
    extract.setNegative(true);
    extract.filter(*rest);
    cloud = rest;
  }
  if (report) *report = r;
  return out;
}

}  // namespace strata
