#include "tfwarp/motion.hpp"

#include <cmath>

#include "av/motion_clip.hpp"
#include "facade.hpp"
#include "motion_clip_impl.hpp"

namespace tfwarp {
namespace {

av::BvhChannel channel_of(const std::string& name, const std::string& joint) {
    for (int c = 0; c < 6; ++c)
        if (name == av::bvh_channel_name(static_cast<av::BvhChannel>(c)))
            return static_cast<av::BvhChannel>(c);
    throw Error(joint + ": unknown channel " + name + " (expected Xposition .. Zrotation)");
}

av::Bvh bvh_of(const std::vector<Joint>& joints, double rate) {
    if (!(std::isfinite(rate) && rate > 0)) throw Error("the rate must be a finite number > 0");
    av::Bvh bvh;
    bvh.frame_time = 1.0 / rate;
    for (std::size_t j = 0; j < joints.size(); ++j) {
        const Joint& in = joints[j];
        if (in.parent < -1 || in.parent >= static_cast<int>(j))
            throw Error(in.name + ": the parent must be -1 or a joint listed before it");
        av::BvhJoint out;
        out.name = in.name;
        out.parent = in.parent;
        out.offset = in.offset;
        for (const std::string& c : in.channels) out.channels.push_back(channel_of(c, in.name));
        out.has_end_site = in.has_end_site;
        out.end_offset = in.end_offset;
        bvh.channel_count += out.channels.size();
        bvh.joints.push_back(std::move(out));
    }
    return bvh;
}

}  // namespace

Motion::Motion() : impl_(std::make_unique<Impl>()) {}
Motion::Motion(const Motion& other) : impl_(std::make_unique<Impl>(*other.impl_)) {}
Motion& Motion::operator=(const Motion& other) {
    if (this != &other) impl_ = std::make_unique<Impl>(*other.impl_);
    return *this;
}
Motion::Motion(Motion&&) noexcept = default;
Motion& Motion::operator=(Motion&&) noexcept = default;
Motion::~Motion() = default;

Motion::Motion(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Motion Motion::read(const std::string& path) {
    return translate_errors([&] {
        auto impl = std::make_unique<Impl>();
        impl->clip = av::read_motion(path);
        if (impl->clip.raw.frames() == 0) throw FileError(path + ": the motion has no frames");
        return Motion(std::move(impl));
    });
}

Motion Motion::from_joints(std::vector<Joint> joints, double rate, std::vector<std::vector<float>> channels) {
    return translate_errors([&] {
        auto impl = std::make_unique<Impl>();
        av::Bvh bvh = bvh_of(joints, rate);
        if (bvh.joints.empty()) throw Error("the skeleton has no joints");
        impl->clip.format = av::MotionFormat::Bvh;
        impl->clip.skeleton = av::skeleton_channels(bvh);
        impl->clip.bvh = std::move(bvh);
        impl->clip.raw.rate = rate;
        Motion m(std::move(impl));
        m.set_channels(std::move(channels));
        return m;
    });
}

void Motion::write(const std::string& path, unsigned threads) const {
    translate_errors(
        [&] { av::write_motion(path, impl_->clip, impl_->clip.raw, threads > 0 ? threads : 1); });
}

bool Motion::is_bvh() const { return impl_->clip.format == av::MotionFormat::Bvh; }
double Motion::rate() const { return impl_->clip.raw.rate; }
std::size_t Motion::frames() const { return impl_->clip.raw.frames(); }
std::size_t Motion::channel_count() const { return impl_->clip.raw.channel_count(); }

std::vector<Joint> Motion::joints() const {
    std::vector<Joint> out;
    if (!is_bvh()) return out;
    for (const av::BvhJoint& j : impl_->clip.bvh.joints) {
        Joint o;
        o.name = j.name;
        o.parent = j.parent;
        o.offset = j.offset;
        for (av::BvhChannel c : j.channels) o.channels.emplace_back(av::bvh_channel_name(c));
        o.has_end_site = j.has_end_site;
        o.end_offset = j.end_offset;
        out.push_back(std::move(o));
    }
    return out;
}

std::vector<std::string> Motion::channel_names() const {
    if (!is_bvh()) return impl_->clip.csv.names;
    std::vector<std::string> out;
    for (const av::BvhJoint& j : impl_->clip.bvh.joints)
        for (av::BvhChannel c : j.channels) out.push_back(j.name + "." + av::bvh_channel_name(c));
    return out;
}

const std::vector<std::vector<float>>& Motion::channels() const { return impl_->clip.raw.channels; }

void Motion::set_channels(std::vector<std::vector<float>> channels) {
    const std::size_t expected = is_bvh() ? impl_->clip.bvh.channel_count : impl_->clip.csv.names.size();
    if (channels.size() != expected)
        throw Error("expected " + std::to_string(expected) + " channels, got " +
                    std::to_string(channels.size()));
    const std::size_t frames = channels.empty() ? 0 : channels.front().size();
    if (frames == 0) throw Error("the motion has no frames");
    for (const std::vector<float>& ch : channels) {
        if (ch.size() != frames) throw Error("channels of unequal length");
        for (float v : ch)
            if (!std::isfinite(v)) throw Error("the motion has a value that is not a finite number");
    }
    impl_->clip.raw.channels = std::move(channels);
}

}  // namespace tfwarp
