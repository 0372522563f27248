#include "skillsynth/proto/network_scope.hpp"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <net/if.h>
#include <netinet/in.h>

#include <cctype>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>
#include <vector>

namespace skillsynth::proto {
namespace {

bool isLoopbackName(const std::string& name) {
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) {
    return name == "lo";
  }
  bool loopback = false;
  bool found = false;
  for (const ifaddrs* a = list; a != nullptr; a = a->ifa_next) {
    if (a->ifa_name != nullptr && name == a->ifa_name) {
      found = true;
      loopback = loopback || (a->ifa_flags & IFF_LOOPBACK) != 0;
    }
  }
  freeifaddrs(list);
  return found ? loopback : name == "lo";
}

bool isLoopbackAddress(const std::string& address) {
  in_addr v4{};
  if (inet_pton(AF_INET, address.c_str(), &v4) == 1) {
    return (ntohl(v4.s_addr) >> 24) == 127;
  }
  in6_addr v6{};
  if (inet_pton(AF_INET6, address.c_str(), &v6) == 1) {
    return IN6_IS_ADDR_LOOPBACK(&v6);
  }
  return isLoopbackName(address);  // Cyclone also takes a name here
}

/// The XML texts of a CYCLONEDDS_URI value: inline fragments and files.
std::vector<std::string> configTexts(const std::string& uri, std::string& unreadable) {
  std::vector<std::string> texts;
  std::size_t at = 0;
  while (at < uri.size()) {
    while (at < uri.size() &&
           (uri[at] == ',' || std::isspace(static_cast<unsigned char>(uri[at])))) {
      ++at;
    }
    if (at >= uri.size()) {
      break;
    }
    if (uri[at] == '<') {  // inline XML: the rest (Cyclone parses up to its end)
      texts.push_back(uri.substr(at));
      break;
    }
    const std::size_t comma = uri.find(',', at);
    std::string file = uri.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
    at = comma == std::string::npos ? uri.size() : comma + 1;
    if (file.rfind("file://", 0) == 0) {
      file.erase(0, 7);
    }
    std::ifstream in(file);
    if (!in) {
      unreadable = file;
      continue;
    }
    std::ostringstream s;
    s << in.rdbuf();
    texts.push_back(s.str());
  }
  return texts;
}

std::string stripComments(std::string xml) {
  for (std::size_t b; (b = xml.find("<!--")) != std::string::npos;) {
    const std::size_t e = xml.find("-->", b);
    xml.erase(b, e == std::string::npos ? std::string::npos : e + 3 - b);
  }
  return xml;
}

}  // namespace

NetworkScope ddsNetworkScopeOf(const std::string& uri) {
  NetworkScope scope;
  if (uri.empty()) {
    scope.why = "no CYCLONEDDS_URI: Cyclone DDS picks a non-loopback interface";
    return scope;
  }
  std::string unreadable;
  const std::vector<std::string> texts = configTexts(uri, unreadable);
  if (!unreadable.empty()) {
    scope.why = "CYCLONEDDS_URI names " + unreadable + ", which cannot be read";
    return scope;
  }
  const std::regex iface_re(R"(<NetworkInterface\b([^>]*)>)");
  const std::regex attr_re(R"re(\b(name|address|autodetermine)\s*=\s*"([^"]*)")re");
  const std::regex old_re(R"(<NetworkInterfaceAddress>\s*([^<]*?)\s*</NetworkInterfaceAddress>)");
  int interfaces = 0;
  for (const std::string& raw : texts) {
    const std::string xml = stripComments(raw);
    for (auto it = std::sregex_iterator(xml.begin(), xml.end(), iface_re);
         it != std::sregex_iterator(); ++it) {
      const std::string attrs = (*it)[1].str();
      ++interfaces;
      for (auto a = std::sregex_iterator(attrs.begin(), attrs.end(), attr_re);
           a != std::sregex_iterator(); ++a) {
        const std::string key = (*a)[1].str();
        const std::string value = (*a)[2].str();
        const bool loopback = key == "name"      ? isLoopbackName(value)
                              : key == "address" ? isLoopbackAddress(value)
                                                 : value != "true";
        if (!loopback) {
          scope.why = ("CYCLONEDDS_URI selects " + key)
                          .append("=\"")
                          .append(value)
                          .append("\", not loopback");
          return scope;
        }
      }
    }
    for (auto it = std::sregex_iterator(xml.begin(), xml.end(), old_re);
         it != std::sregex_iterator(); ++it) {
      ++interfaces;
      const std::string value = (*it)[1].str();
      if (value == "auto" || !isLoopbackAddress(value)) {
        scope.why = "CYCLONEDDS_URI selects NetworkInterfaceAddress " + value + ", not loopback";
        return scope;
      }
    }
  }
  if (interfaces == 0) {
    scope.why = "CYCLONEDDS_URI selects no interface: Cyclone DDS picks a non-loopback one";
    return scope;
  }
  scope.loopback_only = true;
  scope.why = "CYCLONEDDS_URI selects loopback interfaces only";
  return scope;
}

NetworkScope ddsNetworkScope() {
  const char* uri = std::getenv("CYCLONEDDS_URI");
  return ddsNetworkScopeOf(uri != nullptr ? uri : "");
}

}  // namespace skillsynth::proto
