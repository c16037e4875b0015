#include "dds/peer_watch.hpp"

#include <iostream>
#include <utility>

namespace eco::dds {

PeerWatch::PeerWatch(std::string service, std::string peer)
    : service_(std::move(service)), peer_(std::move(peer)) {}

void PeerWatch::update(std::size_t matched) {
  if (matched == matched_) return;
  const char* endpoints = matched == 1 ? " endpoint" : " endpoints";
  if (matched > matched_) {
    std::cerr << service_ << ": " << peer_ << " is up (" << matched << endpoints << ")\n";
  } else {
    std::cerr << service_ << ": lost " << peer_ << " (" << matched << endpoints << " left)\n";
  }
  matched_ = matched;
}

}  // namespace eco::dds
