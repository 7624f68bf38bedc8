#include "fe_bridge/transfer/transfer.hpp"

#include <stdexcept>
#include <string>

#include "adapt/mesh_metric_field.hpp"

namespace aniquad {

struct FieldTransfer::Impl {
  // The locator of MeshMetricField does the work; its stored metrics are not used here.
  explicit Impl(const FeMesh& prior)
      : locator(prior, std::vector<Mat3>(prior.n_nodes(), Mat3::Identity()), "transfer") {}
  adapt::MeshMetricField locator;
};

FieldTransfer::FieldTransfer(const FeMesh& prior) : impl_(std::make_unique<Impl>(prior)) {}
FieldTransfer::~FieldTransfer() = default;

std::vector<NodalField> FieldTransfer::transfer(std::span<const NodalField> fields,
                                                std::span<const Vec3> points) const {
  const FeMesh& mesh = impl_->locator.mesh();
  for (const NodalField& f : fields) {
    const std::size_t expect = mesh.n_nodes() * static_cast<std::size_t>(f.n_components);
    if (f.values.size() != expect)
      throw std::invalid_argument("field '" + f.name + "' has " + std::to_string(f.values.size()) +
                                  " values, mesh has " + std::to_string(mesh.n_nodes()) + " nodes × " +
                                  std::to_string(f.n_components));
  }
  std::vector<NodalField> out;
  for (const NodalField& f : fields)
    out.push_back({f.name, f.n_components, std::vector<double>(points.size() * f.n_components, 0.0)});
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto loc = impl_->locator.locate(points[i]);
    const auto c = static_cast<std::size_t>(loc.cell);
    const int k = mesh.cell_size(c);
    for (std::size_t fi = 0; fi < fields.size(); ++fi) {
      const int nc = fields[fi].n_components;
      for (int comp = 0; comp < nc; ++comp) {
        double v = 0.0;
        for (int j = 0; j < k; ++j) {
          const auto node =
              static_cast<std::size_t>(mesh.cell_nodes[static_cast<std::size_t>(mesh.cell_offsets[c]) + j]);
          v += loc.w[static_cast<std::size_t>(j)] * fields[fi].at(node, comp);
        }
        out[fi].values[i * static_cast<std::size_t>(nc) + static_cast<std::size_t>(comp)] = v;
      }
    }
  }
  return out;
}

}  // namespace aniquad
