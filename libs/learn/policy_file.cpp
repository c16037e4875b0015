#include "learn/policy_file.hpp"

#include <zlib.h>

#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

namespace eco::learn {
namespace {

static_assert(std::endian::native == std::endian::little,
              "the policy payload is written in host order, which must be little-endian");

using nlohmann::json;

constexpr std::string_view kMagic = "ECO-POLICY\n";
constexpr std::string_view kCrcTag = "crc32 ";
constexpr std::size_t kTrailerSize = 6 + 8 + 1;  // "crc32 " + hex + "\n"

std::uint32_t crc32_of(std::string_view bytes) {
  return static_cast<std::uint32_t>(
      ::crc32(0L, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(bytes.size())));
}

std::string hex32(std::uint32_t x) {
  char buf[9];
  std::snprintf(buf, sizeof buf, "%08x", x);
  return buf;
}

json architecture(const Mlp& net) {
  return {{"layers", net.layer_sizes()},
          {"hidden_activation", "tanh"},
          {"output_activation", "linear"}};
}

template <typename T>
void put(std::string& out, const T* data, std::size_t n) {
  out.append(reinterpret_cast<const char*>(data), n * sizeof(T));
}

// Decoding context: every failure names the source.
class Decoder {
 public:
  explicit Decoder(const std::string& name) : name_(name) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw PolicyFileError(name_ + ": " + what);
  }

  std::vector<int> layers(const json& arch, const std::string& which) const {
    if (!arch.is_object()) fail(which + " architecture is missing");
    const json& l = arch.value("layers", json());
    if (!l.is_array() || l.size() < 2) fail(which + ".layers must list at least 2 sizes");
    std::vector<int> sizes;
    for (const json& s : l) {
      if (!s.is_number_integer() || s.get<long>() < 1 || s.get<long>() > 65536) {
        fail(which + ".layers must be integers in [1, 65536]");
      }
      sizes.push_back(s.get<int>());
    }
    if (arch.value("hidden_activation", "") != "tanh" ||
        arch.value("output_activation", "") != "linear") {
      fail(which + ": only tanh hidden and linear output activations are supported");
    }
    return sizes;
  }

  // Reads n values of T from the payload at `pos`, refusing non-finite ones.
  template <typename T, typename Vec>
  Vec take(std::string_view payload, std::size_t& pos, std::size_t n, const char* what) const {
    Vec v(static_cast<Eigen::Index>(n));
    std::memcpy(v.data(), payload.data() + pos, n * sizeof(T));
    pos += n * sizeof(T);
    if (!v.allFinite()) fail(std::string(what) + " contain NaN or infinite values");
    return v;
  }

 private:
  const std::string& name_;
};

Mlp blank_mlp(const std::vector<int>& sizes) {
  MlpInit init;
  init.scheme = InitScheme::scaled;
  return Mlp(sizes, init, 0);
}

}  // namespace

std::string encode_policy(const PolicyBundle& p) {
  if (p.kind != "mrtl" && p.kind != "mtl") {
    throw PolicyFileError("policy kind must be mrtl or mtl, not '" + p.kind + "'");
  }
  if (p.normalizer.size() != p.actor.observation_size()) {
    throw PolicyFileError("the observation normaliser does not match the actor's inputs");
  }
  if (p.critic && p.critic->input_size() != p.actor.observation_size()) {
    throw PolicyFileError("the critic does not take the actor's observations");
  }
  std::string payload;
  const Eigen::VectorXf& a = p.actor.mean_net().parameters();
  put(payload, a.data(), static_cast<std::size_t>(a.size()));
  put(payload, p.actor.log_std().data(), static_cast<std::size_t>(p.actor.log_std().size()));
  if (p.critic) {
    const Eigen::VectorXf& c = p.critic->parameters();
    put(payload, c.data(), static_cast<std::size_t>(c.size()));
  }
  const RunningMoments& m = p.normalizer.moments();
  const double count = m.count();
  const Eigen::VectorXd var = m.variance();
  put(payload, &count, 1);
  put(payload, m.mean().data(), static_cast<std::size_t>(m.size()));
  put(payload, var.data(), static_cast<std::size_t>(var.size()));

  json header = {{"format_version", kPolicyFormatVersion},
                 {"kind", p.kind},
                 {"policy_version", p.policy_version},
                 {"actor", architecture(p.actor.mean_net())},
                 {"critic", p.critic ? architecture(*p.critic) : json(nullptr)},
                 {"normalizer",
                  {{"size", m.size()},
                   {"clip", p.normalizer.settings().clip},
                   {"epsilon", p.normalizer.settings().epsilon}}},
                 {"payload_bytes", payload.size()},
                 {"training_config", p.training_config}};
  // Only when recorded, so that a file written before re-encodes to the same bytes.
  if (!p.nominal.empty()) header["nominal"] = p.nominal;
  std::string out(kMagic);
  out += header.dump();
  out += '\n';
  out += payload;
  const std::uint32_t crc = crc32_of(out);
  out += kCrcTag;
  out += hex32(crc);
  out += '\n';
  return out;
}

PolicyBundle decode_policy(std::string_view bytes, const std::string& name) {
  const Decoder d(name);
  if (!bytes.starts_with(kMagic)) {
    if (kMagic.starts_with(bytes)) d.fail("truncated before the header");
    d.fail("not a policy file (it does not start with ECO-POLICY)");
  }
  const std::size_t header_end = bytes.find('\n', kMagic.size());
  if (header_end == std::string_view::npos) d.fail("truncated inside the header");
  json h;
  try {
    h = json::parse(bytes.substr(kMagic.size(), header_end - kMagic.size()));
  } catch (const json::exception& e) {
    d.fail(std::string("the header is not valid JSON: ") + e.what());
  }
  if (!h.is_object() || !h.contains("format_version") || !h["format_version"].is_number_integer()) {
    d.fail("the header has no integer format_version");
  }
  if (h["format_version"].get<long>() != kPolicyFormatVersion) {
    d.fail("unknown format version " + h["format_version"].dump() + " (this build reads " +
           std::to_string(kPolicyFormatVersion) + ")");
  }
  try {
    const std::string kind = h.at("kind").get<std::string>();
    if (kind != "mrtl" && kind != "mtl") d.fail("unknown policy kind '" + kind + "'");
    const long version = h.at("policy_version").get<long>();
    if (version < 0) d.fail("negative policy_version");
    const std::vector<int> actor_layers = d.layers(h.at("actor"), "actor");
    const json& critic_arch = h.at("critic");
    std::optional<std::vector<int>> critic_layers;
    if (!critic_arch.is_null()) critic_layers = d.layers(critic_arch, "critic");
    const json& norm = h.at("normalizer");
    const long norm_size = norm.at("size").get<long>();
    const NormalizerSettings settings{norm.at("clip").get<double>(),
                                      norm.at("epsilon").get<double>()};
    const auto obs = static_cast<std::size_t>(actor_layers.front());
    const auto actions = static_cast<std::size_t>(actor_layers.back());
    if (norm_size != actor_layers.front())
      d.fail("normalizer.size differs from the actor's inputs");
    if (critic_layers &&
        (critic_layers->front() != actor_layers.front() || critic_layers->back() != 1)) {
      d.fail("the critic must map the actor's observations to one value");
    }

    const auto actor_params = static_cast<std::size_t>(mlp_parameter_count(actor_layers));
    const auto critic_params =
        critic_layers ? static_cast<std::size_t>(mlp_parameter_count(*critic_layers)) : 0;
    const std::size_t expected = 4 * (actor_params + actions + critic_params) + 8 * (1 + 2 * obs);
    const auto declared = h.at("payload_bytes").get<std::size_t>();
    if (declared != expected) {
      d.fail("the payload is declared as " + std::to_string(declared) +
             " bytes but the declared architecture needs " + std::to_string(expected));
    }
    const std::size_t payload_begin = header_end + 1;
    const std::size_t available = bytes.size() - payload_begin;
    if (available < expected + kTrailerSize) {
      d.fail("truncated: " + std::to_string(available) + " bytes after the header, " +
             std::to_string(expected + kTrailerSize) + " expected");
    }
    if (available > expected + kTrailerSize) d.fail("unexpected bytes after the checksum");
    const std::string_view sealed = bytes.substr(0, payload_begin + expected);
    const std::string_view trailer = bytes.substr(payload_begin + expected);
    if (!trailer.starts_with(kCrcTag) || trailer.back() != '\n') d.fail("missing checksum line");
    const std::string stated(trailer.substr(kCrcTag.size(), 8));
    const std::string actual = hex32(crc32_of(sealed));
    if (stated != actual)
      d.fail("checksum mismatch (file says " + stated + ", content is " + actual + ")");

    const std::string_view payload = bytes.substr(payload_begin, expected);
    std::size_t pos = 0;
    Mlp mean_net = blank_mlp(actor_layers);
    mean_net.set_parameters(
        d.take<float, Eigen::VectorXf>(payload, pos, actor_params, "actor weights"));
    Eigen::VectorXf log_std =
        d.take<float, Eigen::VectorXf>(payload, pos, actions, "log_std values");
    std::optional<Mlp> critic;
    if (critic_layers) {
      critic = blank_mlp(*critic_layers);
      critic->set_parameters(
          d.take<float, Eigen::VectorXf>(payload, pos, critic_params, "critic weights"));
    }
    const Eigen::VectorXd count =
        d.take<double, Eigen::VectorXd>(payload, pos, 1, "normaliser counts");
    Eigen::VectorXd mean = d.take<double, Eigen::VectorXd>(payload, pos, obs, "normaliser means");
    Eigen::VectorXd var =
        d.take<double, Eigen::VectorXd>(payload, pos, obs, "normaliser variances");
    return PolicyBundle{kind,
                        version,
                        GaussianPolicy(std::move(mean_net), std::move(log_std)),
                        std::move(critic),
                        ObservationNormalizer(RunningMoments(count(0), mean, var), settings),
                        h.at("training_config").get<std::string>(),
                        h.contains("nominal") ? h.at("nominal").get<std::string>() : ""};
  } catch (const json::exception& e) {
    d.fail(std::string("malformed header: ") + e.what());
  } catch (const std::invalid_argument& e) {
    d.fail(e.what());
  }
}

void save_policy_file(const std::filesystem::path& file, const PolicyBundle& policy) {
  const std::string bytes = encode_policy(policy);
  std::filesystem::path tmp = file;
  tmp += ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) throw PolicyFileError(tmp.string() + ": cannot be written");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) throw PolicyFileError(file.string() + ": cannot be replaced: " + ec.message());
}

PolicyBundle load_policy_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw PolicyFileError(file.string() + ": cannot be read");
  std::stringstream bytes;
  bytes << in.rdbuf();
  return decode_policy(bytes.str(), file.string());
}

}  // namespace eco::learn
