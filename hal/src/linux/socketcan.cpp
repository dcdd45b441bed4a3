#include "bbip/hal/linux/socketcan.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/types.h>
#include <sys/uio.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace bbip::hal {

static_assert(error_class::kBusOff == CAN_ERR_BUSOFF &&
                  error_class::kRestarted == CAN_ERR_RESTARTED &&
                  error_class::kController == CAN_ERR_CRTL,
              "the HAL's error classes are Linux's");
static_assert(error_controller::kRxPassive == CAN_ERR_CRTL_RX_PASSIVE &&
                  error_controller::kTxPassive == CAN_ERR_CRTL_TX_PASSIVE &&
                  error_controller::kActive == CAN_ERR_CRTL_ACTIVE,
              "the HAL's controller bits are Linux's");

SocketCanPort::~SocketCanPort() {
  close();
}

void SocketCanPort::fail(const char* what, int err) {
  std::snprintf(error_, sizeof error_, "%s: %s", what, std::strerror(err));
}

bool SocketCanPort::open(const char* interface, const CanFilter* filters, std::size_t count,
                         bool receive) {
  close();
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    fail("socket(PF_CAN) (no SocketCAN in this kernel?)", errno);
    return false;
  }
  ifreq ifr{};
  std::snprintf(ifr.ifr_name, IFNAMSIZ, "%s", interface);
  if (::ioctl(fd, SIOCGIFINDEX, &ifr) < 0) {
    fail(interface, errno);
    ::close(fd);
    return false;
  }
  const can_err_mask_t err_mask = receive ? CAN_ERR_MASK : 0;
  const int on = 1;
  // A receive queue for a stall of a few hundred ms at a full bus (SO_RCVBUFFORCE needs
  // CAP_NET_ADMIN; otherwise the kernel's rmem_max bounds it).
  const int rcvbuf = 1 << 20;
  if (receive && ::setsockopt(fd, SOL_SOCKET, SO_RCVBUFFORCE, &rcvbuf, sizeof rcvbuf) != 0)
    (void)::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
  bool ok = ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) == 0 &&
            ::setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) == 0 &&
            ::setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on) == 0;
  if (ok && !receive) {
    ok = ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, nullptr, 0) == 0;
  } else if (ok && count > 0) {
    can_filter f[32];
    const std::size_t n = count < 32 ? count : 32;
    for (std::size_t i = 0; i < n; ++i) {
      f[i].can_id = filters[i].id;
      f[i].can_mask = filters[i].mask;
    }
    ok = ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, f,
                      static_cast<socklen_t>(n * sizeof(can_filter))) == 0;
  }
  if (!ok) {
    fail("setsockopt", errno);
    ::close(fd);
    return false;
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) < 0) {
    fail("bind", errno);
    ::close(fd);
    return false;
  }
  fd_ = fd;
  state_ = BusState::kActive;
  return true;
}

void SocketCanPort::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

namespace {

void to_linux(const CanFrame& f, can_frame* cf) {
  *cf = can_frame{};
  cf->can_id = f.id & ((f.flags & CanFrame::kExtended) != 0 ? CAN_EFF_MASK : CAN_SFF_MASK);
  if ((f.flags & CanFrame::kExtended) != 0) cf->can_id |= CAN_EFF_FLAG;
  if ((f.flags & CanFrame::kRemote) != 0) cf->can_id |= CAN_RTR_FLAG;
  if ((f.flags & CanFrame::kError) != 0) cf->can_id = (f.id & CAN_ERR_MASK) | CAN_ERR_FLAG;
  cf->len = f.dlc > 8 ? 8 : f.dlc;
  std::memcpy(cf->data, f.data, 8);
}

}  // namespace

SendStatus SocketCanPort::refused(int err) {
  if (err == ENOBUFS || err == EAGAIN) {
    ++counters_.back_pressure;
    return SendStatus::kBackPressure;
  }
  ++counters_.send_failures;
  return err == ENETDOWN || err == ENXIO || err == ENODEV ? SendStatus::kDown : SendStatus::kError;
}

SendStatus SocketCanPort::send(const CanFrame& f) {
  int sent = 0;
  return send_batch(&f, 1, &sent);
}

SendStatus SocketCanPort::send_batch(const CanFrame* frames, int count, int* sent) {
  *sent = 0;
  if (fd_ < 0) {
    counters_.send_failures += count > 0 ? 1u : 0u;
    return count > 0 ? SendStatus::kDown : SendStatus::kSent;
  }
  can_frame cf[kBatch];
  iovec iov[kBatch];
  mmsghdr msgs[kBatch];
  int done = 0;
  // Bounded: count / kBatch system calls at most, each sending at least one frame or stopping.
  while (done < count) {
    const int n = count - done < kBatch ? count - done : kBatch;
    for (int i = 0; i < n; ++i) {
      to_linux(frames[done + i], &cf[i]);
      iov[i] = iovec{&cf[i], sizeof(can_frame)};
      msgs[i] = mmsghdr{};
      msgs[i].msg_hdr.msg_iov = &iov[i];
      msgs[i].msg_hdr.msg_iovlen = 1;
    }
    const int r = ::sendmmsg(fd_, msgs, static_cast<unsigned>(n), MSG_DONTWAIT);
    if (r > 0) {
      done += r;
      counters_.sent += static_cast<std::uint32_t>(r);
    }
    if (r < n) {
      // sendmmsg reports the error of the first frame it could not send on the next call.
      const int err = r < 0 ? errno : ENOBUFS;
      if (r > 0) {
        const ssize_t again = ::send(fd_, &cf[r], sizeof(can_frame), MSG_DONTWAIT);
        if (again == static_cast<ssize_t>(sizeof(can_frame))) {
          ++done;
          ++counters_.sent;
          continue;
        }
        *sent = done;
        return refused(again < 0 ? errno : EIO);
      }
      *sent = done;
      return refused(err);
    }
  }
  *sent = done;
  return SendStatus::kSent;
}

bool SocketCanPort::refill() {
  rx_count_ = rx_next_ = 0;
  can_frame cf[kBatch];
  iovec iov[kBatch];
  mmsghdr msgs[kBatch];
  alignas(cmsghdr) char control[kBatch]
                               [CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t))];
  for (int i = 0; i < kBatch; ++i) {
    iov[i] = iovec{&cf[i], sizeof(can_frame)};
    msgs[i] = mmsghdr{};
    msgs[i].msg_hdr.msg_iov = &iov[i];
    msgs[i].msg_hdr.msg_iovlen = 1;
    msgs[i].msg_hdr.msg_control = control[i];
    msgs[i].msg_hdr.msg_controllen = sizeof control[i];
  }
  const int n = ::recvmmsg(fd_, msgs, kBatch, MSG_DONTWAIT, nullptr);
  if (n <= 0) return false;  // nothing waiting
  for (int i = 0; i < n; ++i) {
    if (msgs[i].msg_len != sizeof(can_frame)) continue;  // a CAN FD frame: not ours
    CanFrame r;
    msghdr& msg = msgs[i].msg_hdr;
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level != SOL_SOCKET) continue;
      if (c->cmsg_type == SO_TIMESTAMPNS) {
        timespec ts{};
        std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
        r.timestamp_ns = static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
      } else if (c->cmsg_type == SO_RXQ_OVFL) {
        std::uint32_t drops = 0;
        std::memcpy(&drops, CMSG_DATA(c), sizeof drops);
        counters_.rx_dropped += drops - kernel_drops_;
        kernel_drops_ = drops;
      }
    }
    const can_frame& f = cf[i];
    if ((f.can_id & CAN_ERR_FLAG) != 0) {
      r.flags = CanFrame::kError;
      r.id = f.can_id & CAN_ERR_MASK;
    } else {
      r.flags =
          static_cast<std::uint8_t>(((f.can_id & CAN_EFF_FLAG) != 0 ? CanFrame::kExtended : 0) |
                                    ((f.can_id & CAN_RTR_FLAG) != 0 ? CanFrame::kRemote : 0));
      r.id = f.can_id & ((f.can_id & CAN_EFF_FLAG) != 0 ? CAN_EFF_MASK : CAN_SFF_MASK);
    }
    r.dlc = f.len > 8 ? 8 : f.len;
    std::memcpy(r.data, f.data, 8);
    rx_[rx_count_++] = r;
  }
  return rx_count_ > 0;
}

bool SocketCanPort::receive(CanFrame* f) {
  if (fd_ < 0) return false;
  if (rx_next_ >= rx_count_ && !refill()) return false;
  *f = rx_[rx_next_++];
  account_received(*f, &state_, &counters_);
  return true;
}

}  // namespace bbip::hal
