#pragma once
// "mixtool VERSION (commit HASH)": the git commit the binary was built from,
// generated at build time (cmake/version.cmake); "unknown" outside a git checkout.
namespace mixtool {
extern const char* const version_text;
}
