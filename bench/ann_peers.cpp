#include "ann_peers.h"

#include <hnswlib/hnswlib.h>
#include <flann/flann.hpp>

#include "strata/place/distance_kernel.h"

namespace strata::bench {
namespace {

class FlannPeer final : public AnnPeer {
 public:
  FlannPeer(const Descriptors& words, const flann::IndexParams& params, int checks)
      : data_(const_cast<float*>(words.data()), words.rows(), words.cols()), index_(data_, params), checks_(checks) {
    index_.buildIndex();
  }
  Quantized quantize(const float* descriptor, const QuantizeHint&) const override {
    flann::Matrix<float> query(const_cast<float*>(descriptor), 1, data_.cols);
    std::vector<std::vector<size_t>> indices;
    std::vector<std::vector<float>> distances;
    flann::SearchParams params(checks_);
    params.cores = 1;
    const_cast<flann::Index<flann::L2<float>>&>(index_).knnSearch(query, indices, distances, 1, params);
    Quantized out;
    out.word = indices[0].empty() ? -1 : static_cast<int>(indices[0][0]);
    out.squared_distance = distances[0].empty() ? 0 : distances[0][0];
    return out;
  }
  int distances(const float*) const override { return checks_; }

 private:
  flann::Matrix<float> data_;
  flann::Index<flann::L2<float>> index_;
  int checks_;
};

// hnswlib's space with Strata's kernel in place of hnswlib's.
float strataL2(const void* a, const void* b, const void* dimension) {
  static const SquaredDistanceKernel kernel = fastestSquaredDistance();
  return kernel(static_cast<const float*>(a), static_cast<const float*>(b),
                static_cast<int>(*static_cast<const std::size_t*>(dimension)));
}

class StrataL2Space final : public hnswlib::SpaceInterface<float> {
 public:
  explicit StrataL2Space(std::size_t dimension) : dimension_(dimension) {}
  size_t get_data_size() override { return dimension_ * sizeof(float); }
  hnswlib::DISTFUNC<float> get_dist_func() override { return strataL2; }
  void* get_dist_func_param() override { return &dimension_; }

 private:
  std::size_t dimension_;
};

// The counting pass: the index's own function, called through a counter (single-threaded, so a plain global).
hnswlib::DISTFUNC<float> counted_function = nullptr;
long counted = 0;
float countingL2(const void* a, const void* b, const void* parameter) {
  ++counted;
  return counted_function(a, b, parameter);
}

}  // namespace

struct HnswIndex::State {
  std::unique_ptr<hnswlib::SpaceInterface<float>> space;
  std::unique_ptr<hnswlib::HierarchicalNSW<float>> index;
};

HnswIndex::HnswIndex(const Descriptors& words, int M, int ef_construction, bool strata_kernel)
    : state_(std::make_unique<State>()) {
  const auto dimension = static_cast<std::size_t>(words.cols());
  if (strata_kernel) state_->space = std::make_unique<StrataL2Space>(dimension);
  else state_->space = std::make_unique<hnswlib::L2Space>(dimension);
  state_->index = std::make_unique<hnswlib::HierarchicalNSW<float>>(
      state_->space.get(), static_cast<std::size_t>(words.rows()), M, ef_construction, 1);
  for (Eigen::Index i = 0; i < words.rows(); ++i)
    state_->index->addPoint(words.row(i).data(), static_cast<hnswlib::labeltype>(i));
}

HnswIndex::~HnswIndex() = default;

namespace {

class HnswPeer final : public AnnPeer {
 public:
  // ef is the index's own field: the last peer made on an index sets it.
  HnswPeer(hnswlib::HierarchicalNSW<float>& index, int ef) : index_(index) { index_.setEf(ef); }
  Quantized quantize(const float* descriptor, const QuantizeHint&) const override {
    auto result = index_.searchKnn(descriptor, 1);
    Quantized out;
    out.word = static_cast<int>(result.top().second);
    out.squared_distance = result.top().first;
    return out;
  }
  int distances(const float* descriptor) const override {
    counted_function = index_.fstdistfunc_;
    index_.fstdistfunc_ = countingL2;
    counted = 0;
    quantize(descriptor, {});
    index_.fstdistfunc_ = counted_function;
    return static_cast<int>(counted);
  }

 private:
  hnswlib::HierarchicalNSW<float>& index_;
};

}  // namespace

std::unique_ptr<AnnPeer> HnswIndex::search(int ef) const { return std::make_unique<HnswPeer>(*state_->index, ef); }

std::unique_ptr<AnnPeer> flannKMeansTree(const Descriptors& words, int checks, int branching) {
  return std::make_unique<FlannPeer>(words, flann::KMeansIndexParams(branching, 11), checks);
}

std::unique_ptr<AnnPeer> flannKdTrees(const Descriptors& words, int checks, int trees) {
  return std::make_unique<FlannPeer>(words, flann::KDTreeIndexParams(trees), checks);
}

}  // namespace strata::bench
