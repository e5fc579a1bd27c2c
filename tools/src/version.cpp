#include "version.hpp"

#include "lfr/lf/gles/egl_context.hpp"
#include "lfr/platform/build_config.hpp"

namespace lfr::tools {

extern const char* const kGitRevision;  // generated at build time

namespace {

std::string compiler() {
#if defined(__clang__)
  return "clang " __clang_version__;
#elif defined(__GNUC__)
  return "gcc " __VERSION__;
#else
  return "unknown";
#endif
}

}  // namespace

nlohmann::ordered_json gl_info() {
  auto ctx = lf::EglContext::create();
  if (!ctx) {
    return {{"available", false}, {"why", lf::message(ctx.error())}};
  }
  const lf::EglContextInfo& i = ctx->info();
  return {{"available", true},
          {"platform", lf::name(i.platform)},
          {"renderer", i.renderer},
          {"version", i.version},
          {"gles", std::to_string(i.gles_major) + "." + std::to_string(i.gles_minor)},
          {"software", i.software},
          {"extensions",
           {{"texture_compression_dxt1", i.extensions.texture_compression_dxt1},
            {"texture_compression_s3tc", i.extensions.texture_compression_s3tc},
            {"texture_compression_rgtc", i.extensions.texture_compression_rgtc},
            {"texture_compression_bptc", i.extensions.texture_compression_bptc},
            {"texture_compression_astc", i.extensions.texture_compression_astc},
            {"color_buffer_float", i.extensions.color_buffer_float}}}};
}

nlohmann::ordered_json version_info() {
  return {
      {"version", LFR_VERSION_STRING},
      {"git_revision", kGitRevision},
      {"build_type", LFR_BUILD_TYPE},
      {"target", LFR_TARGET_PROCESSOR},
      {"compiler", compiler()},
      {"sanitizers", LFR_SANITIZERS},
      {"parts",
       {{"gles", LFR_WITH_GLES == 1},
        {"aravis", LFR_WITH_ARAVIS == 1},
        {"libusb", LFR_WITH_LIBUSB == 1},
        {"gpiod", LFR_WITH_GPIOD == 1},
        {"umockdev", LFR_WITH_UMOCKDEV == 1},
        {"tools", LFR_WITH_TOOLS == 1}}},
      {"gl", gl_info()},
  };
}

std::string version_text() {
  const nlohmann::ordered_json info = version_info();
  std::string text = "lfr " + info["version"].get<std::string>() + "\n";
  text += "git revision: " + info["git_revision"].get<std::string>() + "\n";
  text += "build type:   " + info["build_type"].get<std::string>() + "\n";
  text += "target:       " + info["target"].get<std::string>() + "\n";
  text += "compiler:     " + info["compiler"].get<std::string>() + "\n";
  if (!info["sanitizers"].get<std::string>().empty()) {
    text += "sanitizers:   " + info["sanitizers"].get<std::string>() + "\n";
  }
  text += "parts:       ";
  for (const auto& [part, on] : info["parts"].items()) {
    text += " " + part + (on.get<bool>() ? "=on" : "=off");
  }
  text += "\n";
  const auto& gl = info["gl"];
  text += "gl:           ";
  text += gl["available"].get<bool>()
              ? gl["renderer"].get<std::string>() + ", " + gl["version"].get<std::string>() + " (" +
                    gl["platform"].get<std::string>() + " platform)"
              : "none: " + gl["why"].get<std::string>() + " (rendering on the CPU)";
  text += "\n";
  return text;
}

}  // namespace lfr::tools
