#include "emissions/neural_moves.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "common/csv.hpp"
#include "emissions/json_layout.hpp"

namespace eco::emissions {
namespace {

using Json = nlohmann::json;

constexpr std::array<std::string_view, Network<double>::kInputs> kExpectedInputs{
    "temperature_C", "relative_humidity_pct", "speed_m_per_s", "accel_m_per_s2", "grade_pct"};

std::string describe(const VehicleClass& c) {
  return "model year " + std::to_string(c.model_year) + ", source type " +
         std::to_string(c.source_type_id()) + " " + std::string(source_type_name(c.source_type)) +
         ", fuel " + std::to_string(c.fuel_type_id()) + " " +
         std::string(fuel_type_name(c.fuel_type));
}

std::string kind_of(const Json& value) {
  if (value.is_string()) return "the string \"" + value.get<std::string>() + "\"";
  return std::string("a JSON ") + value.type_name();
}

// Reads one file's worth of JSON and turns every fault into an EmissionModelError that names the
// file and, inside a submodel, which one.
class ModelFileReader {
 public:
  ModelFileReader(const std::filesystem::path& file, std::string_view text)
      : file_(file.string()), text_(text) {}

  // Parses a part of the file. The part's own error would give positions relative to the part,
  // so on failure the whole file is parsed to report where the fault really is.
  Json parse(std::string_view part) const {
    try {
      return Json::parse(part.begin(), part.end());
    } catch (const Json::exception& part_error) {
      try {
        [[maybe_unused]] const Json whole = Json::parse(text_.begin(), text_.end());
      } catch (const Json::exception& whole_error) {
        throw EmissionModelError(file_ + ": not valid JSON: " + whole_error.what());
      }
      throw EmissionModelError(file_ + ": not valid JSON: " + part_error.what());
    }
  }

  void check_header(const Json& root) const {
    if (!root.is_object()) throw EmissionModelError(file_ + ": the top level must be an object");
    const Json& inputs = field(root, "inputs", file_ + ": ");
    bool inputs_match = inputs.is_array() && inputs.size() == kExpectedInputs.size();
    for (std::size_t i = 0; inputs_match && i < kExpectedInputs.size(); ++i) {
      inputs_match = inputs[i].is_string() && inputs[i].get<std::string>() == kExpectedInputs[i];
    }
    if (!inputs_match) {
      throw EmissionModelError(file_ + ": 'inputs' is " + inputs.dump() +
                               ", expected [\"temperature_C\", \"relative_humidity_pct\", " +
                               "\"speed_m_per_s\", \"accel_m_per_s2\", \"grade_pct\"]");
    }
    // 64x64 matrices read the same either way round, so only the declared layout can tell a
    // transposed export from a correct one.
    const Json& layout = field(root, "layer_weight_layout", file_ + ": ");
    if (!layout.is_string() ||
        layout.get<std::string>().find("weight[out][in]") == std::string::npos) {
      throw EmissionModelError(file_ + ": 'layer_weight_layout' is " + layout.dump() +
                               ", expected weight[out][in]");
    }
    if (!field(root, "models", file_ + ": ").is_array()) {
      throw EmissionModelError(file_ + ": 'models' must be an array of submodels");
    }
  }

  // The identity of submodel `index`, with every field of it checked.
  VehicleClass identity(const Json& model, std::size_t index) const {
    const std::string where = file_ + ": models[" + std::to_string(index) + "]: ";
    if (!model.is_object()) throw EmissionModelError(where + "expected an object");
    const int year = whole_number(model, "model_year", where);
    const int source_type = whole_number(model, "source_type_id", where);
    const int fuel_type = whole_number(model, "fuel_type_id", where);
    const VehicleClass c = from_ids(source_type, fuel_type, year, index);
    check_name(model, "source_type", source_type_name(c.source_type), where);
    check_name(model, "fuel_type", fuel_type_name(c.fuel_type), where);
    return c;
  }

  VehicleClass from_ids(int source_type, int fuel_type, int year, std::size_t index) const {
    try {
      return vehicle_class_from_ids(source_type, fuel_type, year);
    } catch (const VehicleClassError& e) {
      throw EmissionModelError(file_ + ": models[" + std::to_string(index) + "]: " + e.what());
    }
  }

  Submodel submodel(const Json& model, const VehicleClass& c, std::size_t index) const {
    const std::string where =
        file_ + ": models[" + std::to_string(index) + "] (" + describe(c) + "): ";
    const double idling =
        finite_number(field(model, "idling_g_per_s", where), "idling_g_per_s", where);
    if (idling < 0.0) {
      throw EmissionModelError(where + "idling_g_per_s = " + csv::format_number(idling) +
                               " is negative");
    }
    const Json& layers = field(model, "layers", where);
    if (!layers.is_array() || layers.size() != 3) {
      throw EmissionModelError(
          where + "'layers' must be an array of 3 layers (" + kShape + "), got " +
          (layers.is_array() ? std::to_string(layers.size()) + " layers" : kind_of(layers)));
    }
    Network<double> network;
    read_layer(layers[0], 0, network.w1, network.b1, where);
    read_layer(layers[1], 1, network.w2, network.b2, where);
    Eigen::Matrix<double, 1, 1> b3;
    read_layer(layers[2], 2, network.w3, b3, where);
    network.b3 = b3(0);
    return Submodel(c, idling, network);
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw EmissionModelError(file_ + ": " + what);
  }

 private:
  static constexpr const char* kShape = "the network is 5 -> 64 -> 64 -> 1";

  static const Json& field(const Json& object, const char* name, const std::string& where) {
    const auto it = object.find(name);
    if (it == object.end()) {
      throw EmissionModelError(where + "missing field '" + std::string(name) + "'");
    }
    return *it;
  }

  static int whole_number(const Json& object, const char* name, const std::string& where) {
    const Json& value = field(object, name, where);
    if (!value.is_number_integer() || value.get<long long>() < 0 ||
        value.get<long long>() > std::numeric_limits<int>::max()) {
      throw EmissionModelError(where + "'" + name + "' is " + value.dump() +
                               ", expected a whole number");
    }
    return static_cast<int>(value.get<long long>());
  }

  static void check_name(const Json& object, const char* name, std::string_view expected,
                         const std::string& where) {
    const Json& value = field(object, name, where);
    if (!value.is_string() || value.get<std::string>() != expected) {
      throw EmissionModelError(where + "'" + name + "' is " + value.dump() + ", but its id says " +
                               std::string(expected));
    }
  }

  // Finite in float as well as in double, because the batch path runs on the float copy: a
  // weight of 1e300 would be infinite there.
  static double finite_number(const Json& value, const std::string& what,
                              const std::string& where) {
    if (!value.is_number()) {
      throw EmissionModelError(where + what + " is " + kind_of(value) +
                               ", expected a finite number");
    }
    const double x = value.get<double>();
    if (!std::isfinite(x) || std::abs(x) > std::numeric_limits<float>::max()) {
      throw EmissionModelError(where + what + " = " + csv::format_number(x) +
                               " is not a finite number in single precision");
    }
    return x;
  }

  template <typename Weight, typename Bias>
  static void read_layer(const Json& layer, int index, Weight& weight, Bias& bias,
                         const std::string& where) {
    const std::string name = "layers[" + std::to_string(index) + "]";
    if (!layer.is_object()) {
      throw EmissionModelError(where + name + " is " + kind_of(layer) + ", expected an object");
    }
    const Json& rows = field(layer, "weight", where + name + ": ");
    const auto outputs = static_cast<std::size_t>(weight.rows());
    const auto inputs = static_cast<std::size_t>(weight.cols());
    if (!rows.is_array() || rows.size() != outputs) {
      throw EmissionModelError(where + name + ".weight has " + count(rows, "rows") + ", expected " +
                               std::to_string(outputs) + " (" + kShape + ")");
    }
    for (std::size_t r = 0; r < outputs; ++r) {
      const std::string row_name = name + ".weight[" + std::to_string(r) + "]";
      if (!rows[r].is_array() || rows[r].size() != inputs) {
        throw EmissionModelError(where + row_name + " has " + count(rows[r], "columns") +
                                 ", expected " + std::to_string(inputs) + " (" + kShape + ")");
      }
      for (std::size_t c = 0; c < inputs; ++c) {
        weight(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) =
            finite_number(rows[r][c], row_name + "[" + std::to_string(c) + "]", where);
      }
    }
    const Json& biases = field(layer, "bias", where + name + ": ");
    if (!biases.is_array() || biases.size() != outputs) {
      throw EmissionModelError(where + name + ".bias has " + count(biases, "entries") +
                               ", expected " + std::to_string(outputs) + " (" + kShape + ")");
    }
    for (std::size_t r = 0; r < outputs; ++r) {
      bias(static_cast<Eigen::Index>(r)) =
          finite_number(biases[r], name + ".bias[" + std::to_string(r) + "]", where);
    }
  }

  static std::string count(const Json& value, const char* what) {
    if (!value.is_array()) return kind_of(value) + " instead of " + what;
    return std::to_string(value.size()) + " " + what;
  }

  std::string file_;
  std::string_view text_;
};

// Reads a submodel's identity fields through the SAX interface and stops there, so a submodel
// nobody asked for costs no number conversion beyond its first few fields.
class IdentityProbe : public nlohmann::json_sax<Json> {
 public:
  // The identity, when the three ids came as integers before the weights.
  std::optional<std::array<long long, 3>> identity() const {
    if (!year_ || !source_type_ || !fuel_type_) return std::nullopt;
    return std::array<long long, 3>{*year_, *source_type_, *fuel_type_};
  }

  bool null() override { return true; }
  bool boolean(bool) override { return true; }
  bool number_integer(number_integer_t value) override { return record(value); }
  bool number_unsigned(number_unsigned_t value) override {
    return value <= static_cast<number_unsigned_t>(std::numeric_limits<int>::max())
               ? record(static_cast<long long>(value))
               : true;
  }
  bool number_float(number_float_t, const string_t&) override { return true; }
  bool string(string_t&) override { return true; }
  bool binary(binary_t&) override { return true; }
  bool start_object(std::size_t) override {
    ++depth_;
    return true;
  }
  bool key(string_t& name) override {
    if (depth_ == 1) {
      key_ = name;
      if (name == "layers") return false;  // the weights: stop, identity is complete or absent
    }
    return true;
  }
  bool end_object() override {
    --depth_;
    return true;
  }
  bool start_array(std::size_t) override {
    ++depth_;
    return true;
  }
  bool end_array() override {
    --depth_;
    return true;
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override {
    return false;
  }

 private:
  bool record(long long value) {
    if (depth_ != 1) return true;
    if (key_ == "model_year") year_ = value;
    if (key_ == "source_type_id") source_type_ = value;
    if (key_ == "fuel_type_id") fuel_type_ = value;
    return !identity().has_value();
  }

  int depth_ = 0;
  std::string key_;
  std::optional<long long> year_;
  std::optional<long long> source_type_;
  std::optional<long long> fuel_type_;
};

std::string read_model_text(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) {
    throw EmissionModelError(file.string() +
                             ": NeuralMOVES model file not found (set --model-dir, model_dir in "
                             "the fleet config, or ECO_NEURALMOVES_DIR)");
  }
  // One read into a buffer of the file's size: the file is 6 MB and start-up time matters.
  std::ifstream in(file, std::ios::binary | std::ios::ate);
  std::string text;
  if (in) {
    text.resize(static_cast<std::size_t>(in.tellg()));
    in.seekg(0);
    in.read(text.data(), static_cast<std::streamsize>(text.size()));
  }
  if (!in) throw EmissionModelError(file.string() + ": cannot be read");
  return text;
}

// Reads the submodels of `file`: all of them when `only` is null, else those of *only.
std::map<VehicleClass, Submodel> read_submodels(const std::filesystem::path& file,
                                                const std::span<const VehicleClass>* only) {
  const std::string text = read_model_text(file);
  const ModelFileReader reader(file, text);
  const auto wanted = [&](const VehicleClass& c) {
    return only == nullptr || std::find(only->begin(), only->end(), c) != only->end();
  };
  std::map<VehicleClass, std::size_t> seen;
  std::map<VehicleClass, Submodel> submodels;
  // Every submodel's identity is checked, wanted or not, so a duplicate never goes unnoticed.
  const auto check_fresh = [&](const VehicleClass& c, std::size_t index) {
    if (const auto [it, fresh] = seen.emplace(c, index); !fresh) {
      reader.fail("models[" + std::to_string(index) + "] (" + describe(c) +
                  "): duplicate of models[" + std::to_string(it->second) + "]");
    }
  };
  const auto add = [&](const Json& model, std::size_t index) {
    const VehicleClass c = reader.identity(model, index);
    check_fresh(c, index);
    if (wanted(c)) submodels.emplace(c, reader.submodel(model, c, index));
  };

  if (const auto layout = locate_top_level_array(text, "models")) {
    const std::string_view view(text);
    reader.check_header(reader.parse(std::string(view.substr(0, layout->array.begin)) + "[]" +
                                     std::string(view.substr(layout->array.end))));
    for (std::size_t i = 0; i < layout->elements.size(); ++i) {
      const TextSpan span = layout->elements[i];
      const std::string_view part = view.substr(span.begin, span.end - span.begin);
      if (only != nullptr) {
        IdentityProbe probe;
        (void)Json::sax_parse(part.begin(), part.end(), &probe);
        if (const auto ids = probe.identity()) {
          const VehicleClass c =
              reader.from_ids(static_cast<int>((*ids)[1]), static_cast<int>((*ids)[2]),
                              static_cast<int>((*ids)[0]), i);
          if (!wanted(c)) {
            check_fresh(c, i);
            continue;
          }
        }
        // Wanted, or ids missing, misplaced after the weights or not integers: the full read
        // checks everything and says which.
      }
      add(reader.parse(part), i);
    }
  } else {
    // Not shaped as expected: the whole parse says why, or shows the file is valid JSON with a
    // different structure, which check_header then names.
    const Json root = reader.parse(text);
    reader.check_header(root);
    for (std::size_t i = 0; i < root["models"].size(); ++i) add(root["models"][i], i);
  }
  if (only == nullptr && submodels.empty()) reader.fail("'models' holds no submodels");
  if (only != nullptr) {
    for (const VehicleClass& c : *only) {
      if (!submodels.contains(c)) {
        reader.fail("no submodel for " + to_string(c) + " (" + describe(c) + ")");
      }
    }
  }
  return submodels;
}

}  // namespace

NeuralMoves::NeuralMoves(std::filesystem::path file, std::map<VehicleClass, Submodel> submodels)
    : file_(std::move(file)), submodels_(std::move(submodels)) {}

NeuralMoves NeuralMoves::load(const std::filesystem::path& file) {
  return NeuralMoves(file, read_submodels(file, nullptr));
}

NeuralMoves NeuralMoves::load(const std::filesystem::path& file,
                              std::span<const VehicleClass> classes) {
  return NeuralMoves(file, read_submodels(file, &classes));
}

const Submodel* NeuralMoves::find(const VehicleClass& vehicle_class) const {
  const auto it = submodels_.find(vehicle_class);
  return it == submodels_.end() ? nullptr : &it->second;
}

const Submodel& NeuralMoves::submodel(const VehicleClass& vehicle_class) const {
  if (const Submodel* found = find(vehicle_class)) return *found;
  throw EmissionModelError(file_.string() + ": vehicle class " + to_string(vehicle_class) +
                           " was not loaded");
}

std::vector<VehicleClass> NeuralMoves::vehicle_classes() const {
  std::vector<VehicleClass> out;
  for (const auto& [c, model] : submodels_) out.push_back(c);
  return out;
}

}  // namespace eco::emissions
