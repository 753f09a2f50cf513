// The viewer page's parts, embedded at build time (cmake/EmbedText.cmake): the page template, the viewer's script,
// and three.js with its orbit controls from Debian's libjs-three.
#pragma once

#include <string>

namespace strata::viewer_assets {

const std::string& page();           // io/viewer/viewer.html, with @STRATA_...@ markers
const std::string& viewerScript();   // io/viewer/viewer.js
const std::string& three();          // three.min.js
const std::string& orbitControls();  // examples/js/controls/OrbitControls.js

}  // namespace strata::viewer_assets
