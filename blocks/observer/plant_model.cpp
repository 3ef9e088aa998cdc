#include "blocks/observer/plant_model.hpp"

#include "framework/error.hpp"

namespace piezosim::blocks::plant_model {

namespace {
std::string dims(const Eigen::MatrixXd& m) {
  return std::to_string(m.rows()) + "×" + std::to_string(m.cols());
}
}  // namespace

PlantModel::PlantModel(const BlockArgs& args)
    : block_(kModel.read(args)), output_(kModelOutput.read(args)) {
  const bool any = kA.given(args) || kB.given(args) || kC.given(args);
  if (!block_.empty()) {
    if (any) {
      throw kModel.error("is given together with A, B or C",
                         "give either `model` or the matrices A, B and C");
    }
    return;
  }
  if (!output_.empty()) {
    throw kModelOutput.error("needs `model`", "remove it, or name the `model`");
  }
  for (const MatrixParam* p : {&kA, &kB, &kC}) {
    if (!p->given(args)) {
      throw p->error("is missing", "give A, B and C, or name a linear block with `model = \"…\"`");
    }
  }
  LinearModel& m = given_;
  m.a = kA.read(args);
  m.b = kB.read(args);
  m.c = kC.read(args);
  const Eigen::Index n = m.a.rows();
  if (m.a.cols() != n || n == 0) {
    throw kA.error("must be square, got " + dims(m.a), "write A as a list of n rows of n values");
  }
  if (m.b.rows() == 1 && n > 1 && m.b.cols() == n) m.b.transposeInPlace();
  if (m.b.rows() != n) {
    throw kB.error("must have " + std::to_string(n) + " rows (A is " + dims(m.a) + "), got " +
                   dims(m.b));
  }
  if (m.c.cols() != n) {
    throw kC.error("must have " + std::to_string(n) + " columns (A is " + dims(m.a) + "), got " +
                   dims(m.c));
  }
  m.d = Eigen::MatrixXd::Zero(m.c.rows(), m.b.cols());
  m.input_offsets = {0};
  m.output_offsets = {0};
}

LinearModel PlantModel::resolve(const BlockLookup& blocks) const {
  if (!from_block()) return given_;
  return model_of_named_block(blocks, kModel.name, block_, output_);
}

}  // namespace piezosim::blocks::plant_model
