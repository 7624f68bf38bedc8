#pragma once
// The progress events of the pipeline's stages (ProgressEvent, api.hpp), with their lines.
#include <string>

#include "fe_bridge/api/api.hpp"

namespace aniquad {

/// A stage begins: "background: start (3 patches on 2 ranks)".
[[nodiscard]] ProgressEvent stage_start(const std::string& stage, const std::string& what);
/// A stage is done everywhere: "background: done in 0.12 s (1254 triangles)".
[[nodiscard]] ProgressEvent stage_done(const std::string& stage, double seconds, const std::string& what,
                                       std::map<std::string, double> counts = {});
/// What a stage has: "model      case nozzle: 3 patches, …" (neither start nor timed).
[[nodiscard]] ProgressEvent stage_info(const std::string& stage, const std::string& what);
/// One patch's background triangles.
[[nodiscard]] ProgressEvent background_event(const PatchReport& r);
/// One patch's merging front and fallback (SmtResult::seconds_front + seconds_fallback).
[[nodiscard]] ProgressEvent quads_event(const PatchReport& r);
/// One patch's post-processing (SmtResult::seconds_post).
[[nodiscard]] ProgressEvent post_event(const PatchReport& r);

}  // namespace aniquad
