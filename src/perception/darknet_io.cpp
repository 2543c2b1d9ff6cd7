// Darknet cfg facts, .names and the .weights writer (see darknet_io.h).
#include "cotton_rover/perception/darknet_io.h"

#include <algorithm>
#include <cstring>
#include <map>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace cotton_rover {
namespace perception {

namespace {
std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}
bool toInt(const std::string& s, int& out) {
  try {
    size_t used = 0;
    out = std::stoi(s, &used);
    return used == s.size();
  } catch (const std::exception&) {
    return false;
  }
}
std::string readAll(const std::string& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(std::string("cannot open ") + what + " '" + path + "'");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
void writeFloats(std::ostream& out, const std::vector<float>& v) {
  // Darknet files are little-endian; so is every platform this runs on (x86-64, aarch64).
  out.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(float)));
}
}  // namespace

DarknetCfgInfo parseDarknetCfg(const std::string& text) {
  DarknetCfgInfo info;
  // Sections in order, each a type and its key = value pairs.
  std::vector<std::pair<std::string, std::map<std::string, std::string>>> sections;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const auto hash = line.find_first_of("#;");
    if (hash != std::string::npos) line.erase(hash);
    line = trim(line);
    if (line.empty()) continue;
    if (line.front() == '[') {
      const auto close = line.find(']');
      sections.emplace_back(trim(line.substr(1, close == std::string::npos ? std::string::npos : close - 1)),
                            std::map<std::string, std::string>());
      continue;
    }
    const auto eq = line.find('=');
    if (eq == std::string::npos || sections.empty()) continue;
    sections.back().second[trim(line.substr(0, eq))] = trim(line.substr(eq + 1));
  }
  auto get = [](const std::map<std::string, std::string>& kv, const char* key, int fallback) {
    const auto it = kv.find(key);
    int n = fallback;
    return it != kv.end() && toInt(it->second, n) ? n : fallback;
  };

  // Output channels per layer, to count the weights each convolution needs.
  std::vector<int> channels;
  int64_t floats = 0, bn_statistics = 0;
  bool known = true;
  int current = 0;
  for (const auto& [type, kv] : sections) {
    if (type == "net" || type == "network") {
      info.width = get(kv, "width", 0);
      info.height = get(kv, "height", 0);
      info.channels = get(kv, "channels", 0);
      current = info.channels;
      continue;
    }
    if (type == "convolutional" || type == "conv") {
      ++info.convolutional_layers;
      const int filters = get(kv, "filters", 1), size = get(kv, "size", 1),
                groups = std::max(1, get(kv, "groups", 1));
      const bool bn = get(kv, "batch_normalize", 0) == 1;
      floats += static_cast<int64_t>(filters) * (bn ? 4 : 1) +
                static_cast<int64_t>(filters) * (current / groups) * size * size;
      if (bn) bn_statistics += 2 * static_cast<int64_t>(filters);
      current = filters;
    } else if (type == "yolo" || type == "region") {
      info.yolo_classes.push_back(get(kv, "classes", -1));
    } else if (type == "route") {
      const auto it = kv.find("layers");
      int sum = 0;
      std::istringstream list(it == kv.end() ? std::string() : it->second);
      std::string item;
      while (std::getline(list, item, ',')) {
        int idx = 0;
        if (!toInt(trim(item), idx)) {
          known = false;
          break;
        }
        if (idx < 0) idx += static_cast<int>(channels.size());
        if (idx < 0 || idx >= static_cast<int>(channels.size())) {
          known = false;
          break;
        }
        sum += channels[idx];
      }
      current = sum;
    } else if (type == "connected" || type == "local" || type == "deconvolutional" ||
               type == "crnn" || type == "rnn" || type == "lstm" || type == "gru" || type == "reorg") {
      known = false;  // weights or shape rules this count does not model
    }
    // maxpool, upsample, shortcut, dropout, avgpool, softmax, cost: channels unchanged.
    channels.push_back(current);
  }
  info.weight_floats = known ? floats : -1;
  info.parameters = known ? floats - bn_statistics : -1;
  return info;
}

int64_t darknetWeightsHeaderBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  int32_t v[3] = {0, 0, 0};
  if (!in.read(reinterpret_cast<char*>(v), sizeof(v))) return -1;
  return (v[0] * 10 + v[1]) >= 2 ? 20 : 16;
}

DarknetCfgInfo readDarknetCfg(const std::string& path) {
  return parseDarknetCfg(readAll(path, "model cfg"));
}

std::vector<std::string> readClassNames(const std::string& path) {
  std::istringstream in(readAll(path, "class names file"));
  std::vector<std::string> names;
  std::string line;
  while (std::getline(in, line)) {
    line = trim(line);
    if (!line.empty()) names.push_back(line);
  }
  return names;
}

bool writeDarknetWeights(std::ostream& out, const std::vector<DarknetConvWeights>& layers,
                         uint64_t seen) {
  const int32_t header[3] = {0, 2, 0};
  out.write(reinterpret_cast<const char*>(header), sizeof(header));
  out.write(reinterpret_cast<const char*>(&seen), sizeof(seen));
  for (const auto& l : layers) {
    if (!l.bn_scale.empty() &&
        (l.bn_scale.size() != l.bias.size() || l.bn_mean.size() != l.bias.size() ||
         l.bn_var.size() != l.bias.size()))
      return false;
    writeFloats(out, l.bias);
    if (!l.bn_scale.empty()) {
      writeFloats(out, l.bn_scale);
      writeFloats(out, l.bn_mean);
      writeFloats(out, l.bn_var);
    }
    writeFloats(out, l.kernel);
  }
  return static_cast<bool>(out);
}

bool writeDarknetWeightsFile(const std::string& path, const std::vector<DarknetConvWeights>& layers,
                             uint64_t seen) {
  std::ofstream out(path, std::ios::binary);
  if (!out) return false;
  return writeDarknetWeights(out, layers, seen) && static_cast<bool>(out.flush());
}

}  // namespace perception
}  // namespace cotton_rover
