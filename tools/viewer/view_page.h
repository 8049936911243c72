// The `utm view` page: one self-contained HTML file holding the viewer bundle (three.js and
// tools/viewer/src, bundled by esbuild at build time into viewer/viewer.js) and the replay as
// JSON (schema: docs/viewer.md). Nothing is fetched when the page is opened.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "tools/viewer/replay.h"
#include "tools/viewer/replay_conflicts.h"

namespace utm::viewer {

/// Largest number of drone positions written into a page; longer runs keep every stride-th
/// frame (autoStride).
inline constexpr std::size_t kMaxPagePositions = 400000;

/// Where the viewer bundle is, first match of: $UTM_VIEWER_BUNDLE; viewer/viewer.js in the
/// parent folder of the running binary's folder (the build tree: build/tools/utm ->
/// build/viewer/viewer.js); share/utm/viewer/viewer.js there (installed: bin/utm ->
/// share/utm/viewer/viewer.js); the build tree's path compiled in. nullopt when none exists.
std::optional<std::filesystem::path> locateViewerBundle();

/// Smallest frame stride >= 1 that keeps the page within kMaxPagePositions positions.
int autoStride(const Replay& r);

/// The page data: drones, every stride-th frame (positions rounded to 1 cm) with its LoS pairs
/// and decisions, all events, the scene, the zones and a summary. stride >= 1.
nlohmann::json replayJson(const Replay& r, const ReplayConflicts& c, int stride);

/// The whole HTML page: `bundle` is the viewer script's text.
std::string viewerPage(const Replay& r, const ReplayConflicts& c, const std::string& bundle,
                       int stride);

}  // namespace utm::viewer
