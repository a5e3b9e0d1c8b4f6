// The viewer's assets of a build without Node.js or viewer/web/node_modules (viewer/CMakeLists.txt):
// none, so dvr view reports itself unavailable.
#include <cstddef>

namespace dvr::viewer::assets {

extern const bool kAvailable = false;
extern const char* const kScript[] = {""};
extern const std::size_t kScriptParts = 0;
extern const char* const kStyle[] = {""};
extern const std::size_t kStyleParts = 0;

}  // namespace dvr::viewer::assets
