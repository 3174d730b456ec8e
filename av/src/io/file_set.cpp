#include "av/file_set.hpp"

#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include <sys/stat.h>
#include <unistd.h>

#include "av/atomic_file.hpp"
#include "av/error.hpp"
#include "temp_registry.hpp"

namespace av {
namespace {

std::string real_path(const std::string& path) {
    char buf[PATH_MAX];
    return realpath(path.c_str(), buf) ? std::string(buf) : std::string();
}

std::string clash(const FileIdentity& a, const char* what, const FileIdentity& b) {
    return a.path + ": is the same file as the " + what + " " + b.path;
}

}  // namespace

FileIdentity identify_file(const std::string& path) {
    FileIdentity id;
    id.path = path;
    if (path == "-") {
        id.standard_stream = true;
        return id;
    }
    struct stat st {};
    if (stat(path.c_str(), &st) == 0) {
        id.exists = true;
        id.device = st.st_dev;
        id.inode = st.st_ino;
        id.resolved = real_path(path);
        return id;
    }
    // Not made yet: the folder's resolved path and the name, so that "./o.wav", "o.wav" and
    // "sub/../o.wav" are one file.
    const std::filesystem::path p(path);
    const std::string folder = p.has_parent_path() ? p.parent_path().string() : std::string(".");
    const std::string folder_real = real_path(folder);
    id.resolved = folder_real.empty()
                      ? std::filesystem::absolute(p).lexically_normal().string()
                      : (std::filesystem::path(folder_real) / p.filename()).lexically_normal().string();
    return id;
}

bool same_file(const FileIdentity& a, const FileIdentity& b) {
    if (a.standard_stream || b.standard_stream) return a.standard_stream && b.standard_stream;
    if (a.exists && b.exists && a.device == b.device && a.inode == b.inode) return true;
    return !a.resolved.empty() && a.resolved == b.resolved;
}

FileSet::FileSet(FileSet* parent) : parent_(parent), previous_(detail::current_file_set()) {
    detail::current_file_set() = this;
}

FileSet::~FileSet() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        for (const Staged& s : staged_) {
            detail::SignalBlock block;
            unlink(s.temp.c_str());
            detail::unregister_temp(s.temp);
        }
    }
    detail::current_file_set() = previous_;
}

FileSet* FileSet::current() { return detail::current_file_set(); }

const FileSet::Output* FileSet::find_output_locked(const FileIdentity& id) const {
    for (const Output& o : outputs_)
        if (same_file(o.id, id)) return &o;
    return nullptr;
}

void FileSet::check_input_locked(const FileIdentity& in) const {
    if (in.standard_stream) return;  // standard input is never an output
    if (const Output* o = find_output_locked(in)) throw Error(clash(in, "output", o->id));
}

void FileSet::check_output_locked(const FileIdentity& out) const {
    for (const FileIdentity& in : inputs_)
        if (!in.standard_stream && same_file(out, in)) throw Error(clash(out, "input", in));
    if (const Output* o = find_output_locked(out)) {
        if (out.standard_stream)
            throw Error("standard output (-) is written twice: only one output may go there");
        throw Error(clash(out, "output", o->id));
    }
}

void FileSet::add_input(const std::string& path) {
    const FileIdentity id = identify_file(path);
    {
        std::lock_guard<std::mutex> lock(mutex_);
        check_input_locked(id);
        for (const FileIdentity& in : inputs_)
            if (same_file(in, id)) return;
        inputs_.push_back(id);
    }
    if (parent_) parent_->add_input(path);
}

void FileSet::declare(const std::vector<std::string>& inputs, const std::vector<std::string>& outputs) {
    for (const std::string& in : inputs)
        if (!in.empty()) add_input(in);
    std::vector<FileIdentity> ids;
    for (const std::string& out : outputs) {
        if (out.empty()) continue;
        if (out != "-") check_output_path("", out);
        FileIdentity id = identify_file(out);
        for (const FileIdentity& earlier : ids)
            if (same_file(earlier, id))
                throw Error(id.standard_stream ? "standard output (-) is written twice: only one output "
                                                 "may go there"
                                               : clash(id, "output", earlier));
        ids.push_back(id);
    }
    for (const FileIdentity& id : ids) {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            if (find_output_locked(id)) continue;  // declared before, by this command
            check_output_locked(id);
            outputs_.push_back({id, false});
        }
        if (parent_) parent_->add_job_output(id);
    }
}

void FileSet::claim_output(const std::string& path) {
    const FileIdentity id = identify_file(path);
    {
        std::lock_guard<std::mutex> lock(mutex_);
        for (Output& o : outputs_) {
            if (!same_file(o.id, id)) continue;
            if (o.claimed) throw Error(clash(id, "output", o.id));
            o.claimed = true;
            return;
        }
        check_output_locked(id);
        outputs_.push_back({id, true});
    }
    if (parent_) parent_->add_job_output(id);
}

void FileSet::add_job_output(const FileIdentity& id) {
    std::lock_guard<std::mutex> lock(mutex_);
    check_output_locked(id);
    outputs_.push_back({id, true});
}

void FileSet::stage(const std::string& temp, const std::string& target) {
    std::lock_guard<std::mutex> lock(mutex_);
    staged_.push_back({temp, target});
}

void FileSet::commit() {
    std::lock_guard<std::mutex> lock(mutex_);
    while (!staged_.empty()) {
        const Staged s = staged_.front();
        detail::SignalBlock block;
        if (rename(s.temp.c_str(), s.target.c_str()) != 0) {
            const int err = errno;
            throw Error(s.target + ": cannot replace with the finished file: " + std::strerror(err));
        }
        detail::unregister_temp(s.temp);
        staged_.erase(staged_.begin());
    }
}

std::string FileSet::finished_path(const std::string& target) const {
    const FileIdentity id = identify_file(target);
    std::lock_guard<std::mutex> lock(mutex_);
    for (const Staged& s : staged_)
        if (same_file(identify_file(s.target), id)) return s.temp;
    return target;
}

std::string finished_output_path(const std::string& target) {
    const FileSet* set = FileSet::current();
    return set ? set->finished_path(target) : target;
}

void note_input(const std::string& path) {
    if (FileSet* set = FileSet::current()) set->add_input(path);
}

void declare_files(const std::vector<std::string>& inputs, const std::vector<std::string>& outputs) {
    if (FileSet* set = FileSet::current()) {
        set->declare(inputs, outputs);
        return;
    }
    FileSet checks;
    checks.declare(inputs, outputs);
}

void commit_staged_outputs() {
    if (FileSet* set = FileSet::current()) set->commit();
}

}  // namespace av
