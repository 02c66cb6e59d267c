// The ports and parameters of transform.expression, shared with the nodes that do its work by
// other means (batch.expression: bundles shared across a batch).
#pragma once

#include <filesystem>
#include <string>

#include "base/sequence.h"
#include "base/status.h"
#include "models/bundle/apply.h"
#include "models/bundle/bundle.h"
#include "modules/transform/bundle_port.h"
#include "pipeline/contract.h"
#include "pipeline/params.h"

namespace exvis::transform {

inline constexpr pipeline::Input<Sequence> kNeutralSequence{"sequence"};
inline constexpr pipeline::Output<Sequence> kExpressiveSequence{"sequence"};
inline constexpr pipeline::Output<bundle::Bundle> kBundleOutput{"bundle"};
inline constexpr pipeline::Param<std::filesystem::path> kBundleFolder{"bundle"};
inline constexpr pipeline::Param<std::string> kTransformMode{"mode"};
inline constexpr pipeline::Param<std::string> kReconstructionParam{"reconstruction"};
inline constexpr pipeline::Param<double> kIntensity{"intensity"};

// transform.expression's ports and its bundle, mode, reconstruction and intensity parameters.
inline void add_expression_contract(pipeline::Contract& c) {
  c.input(kNeutralSequence, "the neutral sequence; as many values a frame as the bundle's model")
      .output(kExpressiveSequence, "the expressive sequence, in the input's pose and frame rate")
      .output(kBundleOutput, "the bundle, for nodes that show it (sink.viewer's model input)");
  c.param(kBundleFolder, "the expression bundle folder (NAME.bundle, from `exvis train`)").required();
  c.param(kTransformMode,
          "how the ICs change: paper (eq. 8 as printed), level, offset, level-dyn, or default "
          "(the bundle's default_mode)")
      .one_of({"default", "paper", "level", "offset", "level-dyn"})
      .default_value("default");
  c.param(kReconstructionParam,
          "residual: keep what the shape model does not represent; model: paper eq. 1 only")
      .one_of({"residual", "model"})
      .default_value("residual");
  c.param(kIntensity, "0 keeps the input, 1 is the bundle's transform, between: a linear blend")
      .at_least(0)
      .at_most(2)
      .default_value(1.0);
}

// The mode ("default": the bundle's), reconstruction and intensity the parameters ask for.
inline StatusOr<bundle::ApplyOptions> read_expression_params(const pipeline::Params& params,
                                                             const bundle::Bundle& loaded) {
  bundle::ApplyOptions options;
  const std::string mode = params.get(kTransformMode);
  if (mode == "default") {
    options.mode = loaded.default_mode;
  } else {
    StatusOr<expression::TransformMode> parsed = expression::parse_transform_mode(mode);
    if (!parsed.ok()) return parsed.status();
    options.mode = *parsed;
  }
  StatusOr<expression::Reconstruction> reconstruction =
      expression::parse_reconstruction(params.get(kReconstructionParam));
  if (!reconstruction.ok()) return reconstruction.status();
  options.reconstruction = *reconstruction;
  options.intensity = params.get(kIntensity);
  return options;
}

}  // namespace exvis::transform
