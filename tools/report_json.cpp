#include "report_json.hpp"

namespace tfwarp {

void drop_null_members(nlohmann::json& j) {
    if (j.is_object()) {
        for (auto it = j.begin(); it != j.end();) {
            if (it->is_null()) {
                it = j.erase(it);
            } else {
                drop_null_members(*it);
                ++it;
            }
        }
    } else if (j.is_array()) {
        for (nlohmann::json& element : j) drop_null_members(element);
    }
}

}  // namespace tfwarp
