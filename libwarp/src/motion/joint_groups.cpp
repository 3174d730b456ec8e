#include "warp/joint_groups.hpp"

#include <algorithm>
#include <cctype>
#include <functional>

#include "warp/error.hpp"

namespace warp {

namespace {

std::string lower(const std::string& s) {
    std::string out = s;
    for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return out;
}

bool contains_any(const std::string& s, std::initializer_list<const char*> words) {
    for (const char* w : words)
        if (s.find(w) != std::string::npos) return true;
    return false;
}

std::vector<std::vector<std::size_t>> children_of(const SkeletonChannels& s) {
    std::vector<std::vector<std::size_t>> ch(s.joints.size());
    for (std::size_t j = 0; j < s.joints.size(); ++j)
        if (s.joints[j].parent >= 0) ch[s.joints[j].parent].push_back(j);
    return ch;
}

void collect_subtree(std::vector<std::size_t>& out, const std::vector<std::vector<std::size_t>>& ch,
                     std::size_t j) {
    out.push_back(j);
    for (std::size_t c : ch[j]) collect_subtree(out, ch, c);
}

JointGrouping make_grouping(const std::vector<std::string>& group_of_joint, GroupSource source) {
    static const char* kOrder[] = {"left_leg", "right_leg", "left_arm", "right_arm", "spine"};
    JointGrouping g;
    g.source = source;
    for (const char* name : kOrder) {
        JointGroup group{name, {}};
        for (std::size_t j = 0; j < group_of_joint.size(); ++j)
            if (group_of_joint[j] == name) group.joints.push_back(j);
        if (!group.joints.empty()) g.groups.push_back(std::move(group));
    }
    return g;
}

bool four_limbs(const std::vector<std::string>& group_of_joint) {
    for (const char* name : {"left_leg", "right_leg", "left_arm", "right_arm"})
        if (std::find(group_of_joint.begin(), group_of_joint.end(), name) == group_of_joint.end())
            return false;
    return true;
}

// Names: a joint with a side and a limb word starts that limb; its descendants follow it.
std::vector<std::string> groups_by_name(const SkeletonChannels& s) {
    std::vector<std::string> group(s.joints.size(), "spine");
    for (std::size_t j = 0; j < s.joints.size(); ++j) {
        const int parent = s.joints[j].parent;
        if (parent >= 0 && group[parent] != "spine") {
            group[j] = group[parent];
            continue;
        }
        const JointNameClass c = classify_joint_name(s.joints[j].name);
        if (!c.side.empty() && !c.limb.empty()) group[j] = c.side + "_" + c.limb;
    }
    return group;
}

std::size_t subtree_size(const std::vector<std::vector<std::size_t>>& ch, std::size_t j) {
    std::size_t n = 1;
    for (std::size_t c : ch[j]) n += subtree_size(ch, c);
    return n;
}

// The first joint at or below j with at least three children (the pelvis, the chest).
long first_branch(const std::vector<std::vector<std::size_t>>& ch, std::size_t j) {
    while (true) {
        if (ch[j].size() >= 3) return static_cast<long>(j);
        if (ch[j].size() != 1) return -1;
        j = ch[j][0];
    }
}

// Splits the children of `branch` into the one that continues the body (the largest subtree,
// or the one that branches again) and two limbs told apart by the sign of X.
bool split_branch(std::vector<std::string>& group, const SkeletonChannels& s,
                  const std::vector<std::vector<std::size_t>>& ch, std::size_t branch,
                  const std::string& limb, std::size_t& body_child) {
    const auto& kids = ch[branch];
    // The two limbs of a pair have subtrees of (nearly) the same size; the odd one out carries
    // on the body (the spine at the pelvis, the neck at the chest).
    std::size_t body = kids[0];
    std::size_t best_pair_gap = static_cast<std::size_t>(-1);
    for (std::size_t a = 0; a < kids.size(); ++a)
        for (std::size_t b = a + 1; b < kids.size(); ++b) {
            const std::size_t sa = subtree_size(ch, kids[a]), sb = subtree_size(ch, kids[b]);
            const std::size_t gap = sa > sb ? sa - sb : sb - sa;
            if (gap < best_pair_gap && kids.size() == 3) {
                best_pair_gap = gap;
                body = kids[3 - a - b];
            }
        }
    std::vector<std::size_t> limbs;
    for (std::size_t k : kids)
        if (k != body) limbs.push_back(k);
    if (limbs.size() != 2) return false;
    // Where the two limbs start, following a chain whose first joint sits at the parent
    // (a clavicle or hip joint at offset 0).
    auto start_of = [&](std::size_t k) {
        std::size_t j = k;
        while (s.joints[j].offset == std::array<double, 3>{} && ch[j].size() == 1) j = ch[j][0];
        return s.joints[j].offset;
    };
    const std::array<double, 3> o0 = start_of(limbs[0]), o1 = start_of(limbs[1]);
    // The side axis is the one the two limbs differ along most; in a rest pose facing +Z with
    // Y up that is X and +X is the left. Other rest poses may swap the names, not the pairs.
    int axis = 0;
    for (int a = 1; a < 3; ++a)
        if (std::abs(o0[a] - o1[a]) > std::abs(o0[axis] - o1[axis])) axis = a;
    const double x0 = o0[axis], x1 = o1[axis];
    const std::size_t left = x0 > x1 ? limbs[0] : limbs[1];
    const std::size_t right = x0 > x1 ? limbs[1] : limbs[0];
    std::vector<std::size_t> sub;
    collect_subtree(sub, ch, left);
    for (std::size_t j : sub) group[j] = "left_" + limb;
    sub.clear();
    collect_subtree(sub, ch, right);
    for (std::size_t j : sub) group[j] = "right_" + limb;
    body_child = body;
    return true;
}

std::vector<std::string> groups_by_topology(const SkeletonChannels& s) {
    std::vector<std::string> group(s.joints.size(), "spine");
    if (s.joints.empty()) return group;
    const auto ch = children_of(s);
    const long pelvis = first_branch(ch, 0);
    if (pelvis < 0) return group;
    std::size_t spine = 0;
    if (!split_branch(group, s, ch, static_cast<std::size_t>(pelvis), "leg", spine)) return group;
    const long chest = first_branch(ch, spine);
    if (chest < 0) return group;
    std::size_t neck = 0;
    split_branch(group, s, ch, static_cast<std::size_t>(chest), "arm", neck);
    return group;
}

}  // namespace

JointNameClass classify_joint_name(const std::string& name) {
    // Drop a namespace prefix such as "mixamorig:".
    std::string base = name;
    const auto colon = base.find_last_of(':');
    if (colon != std::string::npos) base = base.substr(colon + 1);
    const std::string low = lower(base);
    JointNameClass c;
    auto ends_with = [&](const char* suffix) {
        const std::string s(suffix);
        return low.size() > s.size() && low.compare(low.size() - s.size(), s.size(), s) == 0;
    };
    if (low.rfind("left", 0) == 0 || ends_with("_l") || ends_with(".l") || ends_with(" l") ||
        ends_with("left"))
        c.side = "left";
    else if (low.rfind("right", 0) == 0 || ends_with("_r") || ends_with(".r") || ends_with(" r") ||
             ends_with("right"))
        c.side = "right";
    else if (base.size() >= 2 && (base[0] == 'l' || base[0] == 'L') &&
             std::isupper(static_cast<unsigned char>(base[1])))
        c.side = "left";  // lHip, LHipJoint
    else if (base.size() >= 2 && (base[0] == 'r' || base[0] == 'R') &&
             std::isupper(static_cast<unsigned char>(base[1])))
        c.side = "right";
    if (contains_any(low, {"leg", "hip", "thigh", "knee", "shin", "calf", "ankle", "foot", "toe"}))
        c.limb = "leg";
    else if (contains_any(
                 low, {"arm", "shoulder", "clavicle", "collar", "elbow", "wrist", "hand", "finger", "thumb"}))
        c.limb = "arm";
    return c;
}

JointGrouping automatic_joint_groups(const SkeletonChannels& skeleton) {
    const std::vector<std::string> by_name = groups_by_name(skeleton);
    if (four_limbs(by_name)) return make_grouping(by_name, GroupSource::Names);
    const std::vector<std::string> by_shape = groups_by_topology(skeleton);
    if (four_limbs(by_shape)) return make_grouping(by_shape, GroupSource::Topology);
    JointGrouping whole;
    whole.source = GroupSource::WholeBody;
    JointGroup body{"body", {}};
    for (std::size_t j = 0; j < skeleton.joints.size(); ++j) body.joints.push_back(j);
    if (!body.joints.empty()) whole.groups.push_back(std::move(body));
    return whole;
}

JointGrouping explicit_joint_groups(
    const SkeletonChannels& skeleton,
    const std::vector<std::pair<std::string, std::vector<std::string>>>& groups) {
    JointGrouping g;
    g.source = GroupSource::Explicit;
    std::vector<char> taken(skeleton.joints.size(), 0);
    for (const auto& [name, joints] : groups) {
        JointGroup group{name, {}};
        for (const std::string& jn : joints) {
            auto it = std::find_if(skeleton.joints.begin(), skeleton.joints.end(),
                                   [&](const JointChannels& j) { return j.name == jn; });
            if (it == skeleton.joints.end()) throw Error("group '" + name + "': no joint named '" + jn + "'");
            const auto j = static_cast<std::size_t>(it - skeleton.joints.begin());
            if (taken[j]) throw Error("group '" + name + "': joint '" + jn + "' is already in another group");
            taken[j] = 1;
            group.joints.push_back(j);
        }
        if (!group.joints.empty()) g.groups.push_back(std::move(group));
    }
    JointGroup rest{"rest", {}};
    for (std::size_t j = 0; j < skeleton.joints.size(); ++j)
        if (!taken[j]) rest.joints.push_back(j);
    if (!rest.joints.empty()) g.groups.push_back(std::move(rest));
    return g;
}

const char* group_source_name(GroupSource s) {
    switch (s) {
        case GroupSource::Names:
            return "names";
        case GroupSource::Topology:
            return "topology";
        case GroupSource::WholeBody:
            return "whole body";
        case GroupSource::Explicit:
            return "explicit";
    }
    return "";
}

}  // namespace warp
