#include "av/media_plugin.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <memory>

#include "av/error.hpp"
#include "temp_registry.hpp"

namespace av {
namespace {

struct DlCloser {
    void operator()(void* handle) const { dlclose(handle); }
};
using LibraryHandle = std::unique_ptr<void, DlCloser>;

std::string executable_dir() {
    std::string buf(4096, '\0');
    const ssize_t n = readlink("/proc/self/exe", buf.data(), buf.size());
    if (n <= 0 || static_cast<std::size_t>(n) >= buf.size()) return "";
    buf.resize(static_cast<std::size_t>(n));
    const std::size_t slash = buf.rfind('/');
    return slash == std::string::npos ? "" : buf.substr(0, slash);
}

// Loaded once per process and never closed: the table points into the library, FFmpeg and
// fontconfig keep process-lifetime state, and LeakSanitizer's suppressions need their symbols
// at exit. The handle closes the library only when it turns out not to be a usable plugin.
struct LoadedPlugin {
    const MediaPlugin* table = nullptr;

    LoadedPlugin() {
        std::vector<std::string> candidates;
        const std::string exe = executable_dir();
        if (!exe.empty()) candidates.push_back(exe + "/" + kMediaPluginFile);
#ifdef TFWARP_MEDIA_PLUGIN_INSTALL_DIR
        // Installed: bin/tfwarp finds lib/tfwarp/ (the library folder of the same prefix).
        if (!exe.empty())
            candidates.push_back(exe + "/../" TFWARP_MEDIA_PLUGIN_INSTALL_DIR "/" + kMediaPluginFile);
#endif
#ifdef TFWARP_MEDIA_PLUGIN_DIR
        candidates.push_back(std::string(TFWARP_MEDIA_PLUGIN_DIR) + "/" + kMediaPluginFile);
#endif
        std::string tried;
        for (const std::string& path : candidates) {
            if (access(path.c_str(), F_OK) != 0) {
                tried += (tried.empty() ? "" : ", ") + path + " (missing)";
                continue;
            }
            dlerror();
            LibraryHandle handle(dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL));
            if (!handle) {
                const char* why = dlerror();
                throw Error(
                    path + ": cannot load the media plugin (FFmpeg/cairo): " + (why ? why : "dlopen failed"));
            }
            // The plugin's copy of av keeps its temporaries in this process's registry (the
            // signal handlers see them) and its outputs in the running command's FileSet.
            using Share = void (*)(void*);
            if (const auto share = reinterpret_cast<Share>(dlsym(handle.get(), "tfwarp_share_process_files")))
                share(detail::process_files_of_host());
            using Entry = const MediaPlugin* (*)();
            const auto entry = reinterpret_cast<Entry>(dlsym(handle.get(), kMediaPluginEntry));
            if (!entry) throw Error(path + ": not a tfwarp media plugin (no " + kMediaPluginEntry + ")");
            table = entry();
            if (!table || table->version != kMediaPluginVersion || table->size < sizeof(MediaPlugin))
                throw Error(path + ": media plugin of another tfwarp version (table version " +
                            std::to_string(table ? table->version : 0) + ", expected " +
                            std::to_string(kMediaPluginVersion) + ")");
            static_cast<void>(handle.release());  // kept for the process's life (see above)
            return;
        }
        throw Error(std::string(kMediaPluginFile) +
                    ": the media plugin (FFmpeg/cairo, needed for "
                    "MP4/MKV/MP3 input, preview and plot) was not found; looked for " +
                    tried);
    }
};

}  // namespace

const MediaPlugin& media_plugin() {
    static const LoadedPlugin plugin;  // a failed load throws and is tried again next call
    return *plugin.table;
}

}  // namespace av
