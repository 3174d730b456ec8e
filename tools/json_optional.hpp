#pragma once
// std::optional members in the report structs: an empty one is written as null by the
// serializer below and then left out of the report by report_json (tools/report_json.hpp), so a
// field that does not apply to a run is absent rather than null.
#include <optional>

#include <nlohmann/json.hpp>

namespace nlohmann {

template <class T>
struct adl_serializer<std::optional<T>> {
    static void to_json(json& j, const std::optional<T>& value) {
        if (value)
            j = *value;
        else
            j = nullptr;
    }
    static void from_json(const json& j, std::optional<T>& value) {
        if (j.is_null())
            value.reset();
        else
            value = j.get<T>();
    }
};

}  // namespace nlohmann
