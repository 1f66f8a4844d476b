#include "common/json.h"

#include "common/error.h"
#include "common/file_integrity.h"
#include "common/provenance.h"

#include <nlohmann/json.hpp>

#include <fstream>

namespace cocoa
{
  using Json = nlohmann::ordered_json;

  JsonObject::JsonObject()
    : j(std::make_unique<Json>(Json::object()))
  {}
  JsonObject::~JsonObject() = default;
  JsonObject::JsonObject(const JsonObject &o)
    : j(std::make_unique<Json>(*o.j))
  {}
  JsonObject &
  JsonObject::operator=(const JsonObject &o)
  {
    *j = *o.j;
    return *this;
  }

  JsonObject &
  JsonObject::add(const std::string &key, double value)
  {
    (*j)[key] = value; // dump() writes NaN and infinities as null
    return *this;
  }
  JsonObject &
  JsonObject::add(const std::string &key, const std::string &value)
  {
    (*j)[key] = value;
    return *this;
  }
  JsonObject &
  JsonObject::add(const std::string &key, const char *value)
  {
    return add(key, std::string(value));
  }
  JsonObject &
  JsonObject::add(const std::string &key, bool value)
  {
    (*j)[key] = value;
    return *this;
  }
  JsonObject &
  JsonObject::add(const std::string &key, const std::vector<double> &values)
  {
    (*j)[key] = values;
    return *this;
  }
  JsonObject &
  JsonObject::add(const std::string &key, const std::vector<std::string> &values)
  {
    (*j)[key] = values;
    return *this;
  }
  JsonObject &
  JsonObject::add(const std::string &key, const JsonObject &value)
  {
    (*j)[key] = *value.j;
    return *this;
  }

  std::string
  JsonObject::str() const
  {
    Json              file = *j;
    const Provenance  p    = provenance_now();
    file[provenance_member] = {{provenance_keys[0], p.version},
                               {provenance_keys[1], p.revision},
                               {provenance_keys[2], p.parameters_hash},
                               {provenance_keys[3], p.created_utc}};
    // Invalid UTF-8 in a string is replaced rather than thrown on.
    return file.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
  }

  Json
  read_json(const std::string &path)
  {
    verify_file(path);
    std::ifstream in(path);
    if (!in)
      throw InputError("Cannot open '" + path + "'.");
    try
      {
        Json j = Json::parse(in);
        if (!j.is_object())
          throw InputError("'" + path + "' is not a JSON object.");
        return j;
      }
    catch (const Json::parse_error &e)
      {
        throw InputError("'" + path + "' is not a valid result file (" + e.what() +
                         "); it may be truncated: rerun the stage that wrote it.");
      }
  }

  std::vector<std::pair<std::string, std::string>>
  read_flat_json(const std::string &path)
  {
    std::vector<std::pair<std::string, std::string>> out;
    const Json j = read_json(path); // items() refers to it: keep it alive
    for (const auto &[key, value] : j.items())
      out.emplace_back(key, value.is_string() ? value.get<std::string>() : value.dump());
    return out;
  }
} // namespace cocoa
