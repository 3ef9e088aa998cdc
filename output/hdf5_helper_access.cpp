// HelperAccess and the helper's side of it (hdf5_file_access.hpp).
//
// The parent and piezosim-hdf5-reader talk over a Unix socket pair (a socket, not pipes: a write
// to a helper that died must be an error, MSG_NOSIGNAL, not a SIGPIPE that ends the parent).
// Every message is a length (8 bytes) and a payload; a read's values follow its reply raw, so
// a table of a gigabyte is not copied into a message first. The helper is started with
// posix_spawn (safe beside a sweep's threads, which fork is not: a thread inside HDF5 at the
// fork would leave HDF5's lock held in the child) in a process group of its own, so a Ctrl-C
// at the terminal reaches the parent only, which ends the helper by closing the socket.
#include <dlfcn.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <string_view>
#include <system_error>

#include "framework/error.hpp"
#include "output/hdf5_file_access.hpp"

extern char** environ;

namespace piezosim::hdf5 {

namespace {

constexpr const char* kHelperName = "piezosim-hdf5-reader";
constexpr const char* kHelperVariable = "PIEZOSIM_HDF5_READER";

enum class Op : std::uint8_t {
  has_dataset = 1,
  datasets = 2,
  read = 3,
  dimension_scale = 4,
  string_attribute = 5,
};

enum class Status : std::uint8_t { ok = 0, error = 1 };

/// A message being written: fixed-width integers and length-prefixed strings.
class MessageOut {
 public:
  MessageOut& u8(std::uint8_t v) {
    bytes_.push_back(static_cast<char>(v));
    return *this;
  }
  MessageOut& u64(std::uint64_t v) {
    bytes_.append(reinterpret_cast<const char*>(&v), sizeof v);
    return *this;
  }
  MessageOut& text(const std::string& s) {
    u64(s.size());
    bytes_ += s;
    return *this;
  }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

/// A message being read; `ok()` turns false at the first field past its end.
class MessageIn {
 public:
  /// `bytes` must outlive the reader.
  explicit MessageIn(std::string_view bytes) : bytes_(bytes) {}
  std::uint8_t u8() {
    if (!take(1)) return 0;
    return static_cast<std::uint8_t>(bytes_[pos_ - 1]);
  }
  std::uint64_t u64() {
    std::uint64_t v = 0;
    if (take(sizeof v)) std::memcpy(&v, bytes_.data() + pos_ - sizeof v, sizeof v);
    return v;
  }
  std::string text() {
    const std::uint64_t n = u64();
    if (!ok_ || n > bytes_.size() - pos_) {
      ok_ = false;
      return {};
    }
    pos_ += static_cast<std::size_t>(n);
    return std::string(
        bytes_.substr(pos_ - static_cast<std::size_t>(n), static_cast<std::size_t>(n)));
  }
  bool ok() const { return ok_; }

 private:
  bool take(std::size_t n) {
    if (!ok_ || n > bytes_.size() - pos_) {
      ok_ = false;
      return false;
    }
    pos_ += n;
    return true;
  }
  std::string_view bytes_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

bool send_all(int fd, const void* data, std::size_t n) {
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t k = ::send(fd, p, n, MSG_NOSIGNAL);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return false;
    p += k;
    n -= static_cast<std::size_t>(k);
  }
  return true;
}

/// False at the end of the stream or on an error (the other side is gone).
bool recv_all(int fd, void* data, std::size_t n) {
  char* p = static_cast<char*>(data);
  while (n > 0) {
    const ssize_t k = ::recv(fd, p, n, 0);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return false;
    p += k;
    n -= static_cast<std::size_t>(k);
  }
  return true;
}

bool send_message(int fd, const std::string& payload) {
  const std::uint64_t n = payload.size();
  return send_all(fd, &n, sizeof n) && send_all(fd, payload.data(), payload.size());
}

/// A message is at most this long (a file of 10⁶ datasets lists in ~50 MB); only a read's raw
/// values, which follow its reply, are longer.
constexpr std::uint64_t kMaxMessage = std::uint64_t{1} << 28;

bool recv_message(int fd, std::string& payload) {
  std::uint64_t n = 0;
  if (!recv_all(fd, &n, sizeof n) || n > kMaxMessage) return false;
  payload.resize(static_cast<std::size_t>(n));
  return recv_all(fd, payload.data(), payload.size());
}

std::string reply_error(const std::string& what) {
  return MessageOut().u8(static_cast<std::uint8_t>(Status::error)).text(what).bytes();
}

std::string signal_name(int sig) {
  const char* abbrev = sigabbrev_np(sig);
  return abbrev != nullptr ? "SIG" + std::string(abbrev) : "signal " + std::to_string(sig);
}

/// The client: one helper process for one open file.
class HelperAccess final : public FileAccess {
 public:
  HelperAccess(std::string path, const std::string& program);
  ~HelperAccess() override;
  HelperAccess(const HelperAccess&) = delete;
  HelperAccess& operator=(const HelperAccess&) = delete;

  /// The reply to opening the file (the first message the helper sends).
  void await_open();

  bool has_dataset(const std::string& dataset) override {
    const std::lock_guard<std::mutex> lock(mutex_);
    const std::string reply =
        ask(MessageOut().u8(static_cast<std::uint8_t>(Op::has_dataset)).text(dataset), dataset);
    MessageIn in(reply);
    const bool yes = in.u8() != 0;
    check(in, dataset);
    return yes;
  }

  std::vector<std::string> datasets(const std::string& group) override {
    const std::lock_guard<std::mutex> lock(mutex_);
    const std::string reply =
        ask(MessageOut().u8(static_cast<std::uint8_t>(Op::datasets)).text(group), group);
    MessageIn in(reply);
    std::vector<std::string> out;  // not reserved: the count is the helper's word
    for (std::uint64_t n = in.u64(); in.ok() && n > 0; --n) out.push_back(in.text());
    check(in, group);
    return out;
  }

  Hdf5Matrix read(const std::string& dataset, std::size_t max_values) override;
  void close() override;

  std::string dimension_scale(const std::string& dataset, unsigned dim) override {
    const std::lock_guard<std::mutex> lock(mutex_);
    const std::string reply =
        ask(MessageOut().u8(static_cast<std::uint8_t>(Op::dimension_scale)).text(dataset).u64(dim),
            dataset);
    MessageIn in(reply);
    std::string name = in.text();
    check(in, dataset);
    return name;
  }

  std::string string_attribute(const std::string& object, const std::string& name) override {
    const std::lock_guard<std::mutex> lock(mutex_);
    const std::string reply = ask(
        MessageOut().u8(static_cast<std::uint8_t>(Op::string_attribute)).text(object).text(name),
        object);
    MessageIn in(reply);
    std::string value = in.text();
    check(in, object);
    return value;
  }

 private:
  /// Sends `request` and returns the payload of its `ok` reply (receive()).
  std::string ask(const MessageOut& request, const std::string& object);
  /// The next reply's payload past its status byte when it is `ok`; an `error` reply is thrown
  /// as the helper's Error, and a helper that died as what ended it.
  std::string receive(const std::string& object);
  /// A reply that does not parse means the helper is not piezosim's: treated as its death.
  void check(const MessageIn& in, const std::string& object) {
    if (!in.ok()) lost(object, "sent a reply that does not parse");
  }
  /// The helper is gone (or misbehaves): reaps it and throws what happened.
  [[noreturn]] void lost(const std::string& object, const std::string& what);
  /// Closes the socket and reaps the helper (end_helper()); true when it had to be killed.
  bool hang_up();
  /// Reaps the helper once its socket is closed; true when it had to be killed.
  bool end_helper();
  std::string helper_name() const { return std::filesystem::path(program_).filename().string(); }

  std::string path_;
  std::string program_;
  int socket_ = -1;
  pid_t pid_ = -1;
  int wait_status_ = 0;
  std::string failure_;  // once the helper is lost, every later call throws this
  std::mutex mutex_;     // one request at a time on the socket
};

HelperAccess::HelperAccess(std::string path, const std::string& program)
    : path_(std::move(path)), program_(program) {
  int sv[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0) {
    throw Error("HDF5 file '" + path_ + "': cannot make a socket for " + program_ + ": " +
                std::strerror(errno));
  }
  socket_ = sv[0];
  posix_spawn_file_actions_t actions;
  posix_spawnattr_t attr;
  posix_spawn_file_actions_init(&actions);
  posix_spawnattr_init(&attr);
  // The helper reads and writes its end as fd 0 (dup2 clears its close-on-exec flag); its
  // stdout and stderr are the parent's (a sanitizer's report in the asan build lands there).
  posix_spawn_file_actions_adddup2(&actions, sv[1], 0);
  // Nothing else of the parent's: HDF5 opens its files without close-on-exec, and a helper
  // holding a sweep's run file open would keep its lock (flock) alive past the parent's close.
  posix_spawn_file_actions_addclosefrom_np(&actions, 3);
  sigset_t defaults;
  sigemptyset(&defaults);
  for (const int sig : {SIGPIPE, SIGINT, SIGTERM, SIGHUP, SIGQUIT}) sigaddset(&defaults, sig);
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setpgroup(&attr, 0);
  posix_spawnattr_setflags(&attr,
                           POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETPGROUP);
  std::string arg0 = program_;
  std::string arg1 = path_;
  char* argv[] = {arg0.data(), arg1.data(), nullptr};
  const int rc = ::posix_spawn(&pid_, program_.c_str(), &actions, &attr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  ::close(sv[1]);
  if (rc != 0) {
    pid_ = -1;
    ::close(socket_);
    socket_ = -1;
    throw Error("HDF5 file '" + path_ + "': cannot start piezosim's HDF5 reading helper " +
                program_ + " (" + std::strerror(rc) + "); reinstall piezosim, or set " +
                kHelperVariable + " to the program");
  }
}

HelperAccess::~HelperAccess() { hang_up(); }

bool HelperAccess::hang_up() {
  if (socket_ >= 0) ::close(socket_);  // the helper reads the end of its input and exits
  socket_ = -1;
  return end_helper();
}

bool HelperAccess::end_helper() {
  if (pid_ < 0) return false;
  // A helper that is ending (it closed the socket, or it crashed) is gone within milliseconds;
  // one that is still running after a second with its socket closed is not piezosim's helper
  // as it should be, and is killed rather than waited for.
  for (int ms = 0; ms < 1000; ++ms) {
    const pid_t r = ::waitpid(pid_, &wait_status_, WNOHANG);
    if (r == pid_ || (r < 0 && errno != EINTR)) {
      pid_ = -1;
      return false;
    }
    ::usleep(1000);
  }
  ::kill(pid_, SIGKILL);
  while (::waitpid(pid_, &wait_status_, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  return true;
}

void HelperAccess::lost(const std::string& object, const std::string& what) {
  const bool killed = hang_up();
  std::string msg = "HDF5 file '" + path_ + "'";
  if (!object.empty()) msg += ", '" + object + "'";
  const std::string helper = helper_name();
  if (killed) {
    msg += ": piezosim's reading process " + helper + " " + what + " (and was stopped)";
  } else if (WIFSIGNALED(wait_status_)) {
    msg += ": HDF5 crashed reading it (" + signal_name(WTERMSIG(wait_status_)) +
           ", in piezosim's reading process " + helper + ")";
  } else if (WIFEXITED(wait_status_) && WEXITSTATUS(wait_status_) != 0) {
    msg += ": piezosim's reading process " + helper + " stopped with status " +
           std::to_string(WEXITSTATUS(wait_status_)) + " reading it";
  } else {
    msg += ": piezosim's reading process " + helper + " " + what;
  }
  failure_ = msg + "; the file is corrupt or not one HDF5 1.10 can read: write it again " +
             "(h5dump FILE shows whether HDF5 can read it)";
  throw Error(failure_);
}

void HelperAccess::close() {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (!failure_.empty()) throw Error(failure_);
  const bool killed = hang_up();
  std::string end;
  if (killed) {
    end = "did not end when its socket closed (and was stopped)";
  } else if (WIFSIGNALED(wait_status_)) {
    end = "ended with " + signal_name(WTERMSIG(wait_status_));
  } else if (WIFEXITED(wait_status_) && WEXITSTATUS(wait_status_) != 0) {
    end = "ended with status " + std::to_string(WEXITSTATUS(wait_status_));
  }
  if (!end.empty()) {
    throw Error("HDF5 file '" + path_ + "': piezosim's reading process " + helper_name() + " " +
                end + " after reading it");
  }
}

std::string HelperAccess::ask(const MessageOut& request, const std::string& object) {
  if (!failure_.empty()) throw Error(failure_);
  if (!send_message(socket_, request.bytes())) lost(object, "ended without a reply");
  return receive(object);
}

std::string HelperAccess::receive(const std::string& object) {
  std::string reply;
  if (!recv_message(socket_, reply)) lost(object, "ended without a reply");
  MessageIn in(reply);
  const std::uint8_t status = in.u8();
  if (!in.ok() || status > static_cast<std::uint8_t>(Status::error)) {
    lost(object, "sent a reply that does not parse");
  }
  if (status == static_cast<std::uint8_t>(Status::error)) {
    std::string what = in.text();
    check(in, object);
    throw Error(what);
  }
  return reply.substr(1);
}

void HelperAccess::await_open() {
  const std::lock_guard<std::mutex> lock(mutex_);
  receive("");  // an `ok` carries nothing
}

Hdf5Matrix HelperAccess::read(const std::string& dataset, std::size_t max_values) {
  const std::lock_guard<std::mutex> lock(mutex_);
  const std::string reply = ask(
      MessageOut().u8(static_cast<std::uint8_t>(Op::read)).text(dataset).u64(max_values), dataset);
  MessageIn in(reply);
  Hdf5Matrix m;
  const std::uint64_t rows = in.u64();
  const std::uint64_t cols = in.u64();
  check(in, dataset);
  std::uint64_t count = 0;
  if (__builtin_mul_overflow(rows, cols, &count) || count > max_values) {
    lost(dataset, "announced more values than were asked for");
  }
  m.rows = static_cast<std::size_t>(rows);
  m.cols = static_cast<std::size_t>(cols);
  m.data.resize(static_cast<std::size_t>(count));
  if (!recv_all(socket_, m.data.data(), m.data.size() * sizeof(double))) {
    lost(dataset, "ended in the middle of the values");
  }
  return m;
}

/// Answers one request on `file`; the reply is sent by the caller, a read's values here.
std::string answer(FileAccess& file, MessageIn& in, int fd, bool& sent_values) {
  const auto op = static_cast<Op>(in.u8());
  MessageOut ok;
  ok.u8(static_cast<std::uint8_t>(Status::ok));
  switch (op) {
    case Op::has_dataset: {
      const std::string dataset = in.text();
      if (!in.ok()) break;
      return ok.u8(file.has_dataset(dataset) ? 1 : 0).bytes();
    }
    case Op::datasets: {
      const std::string group = in.text();
      if (!in.ok()) break;
      const std::vector<std::string> names = file.datasets(group);
      ok.u64(names.size());
      for (const std::string& n : names) ok.text(n);
      return ok.bytes();
    }
    case Op::read: {
      const std::string dataset = in.text();
      const std::uint64_t max_values = in.u64();
      if (!in.ok()) break;
      const Hdf5Matrix m = file.read(dataset, static_cast<std::size_t>(max_values));
      ok.u64(m.rows).u64(m.cols);
      if (send_message(fd, ok.bytes())) {
        send_all(fd, m.data.data(), m.data.size() * sizeof(double));
      }
      sent_values = true;
      return {};
    }
    case Op::dimension_scale: {
      const std::string dataset = in.text();
      const std::uint64_t dim = in.u64();
      if (!in.ok()) break;
      return ok.text(file.dimension_scale(dataset, static_cast<unsigned>(dim))).bytes();
    }
    case Op::string_attribute: {
      const std::string object = in.text();
      const std::string name = in.text();
      if (!in.ok()) break;
      return ok.text(file.string_attribute(object, name)).bytes();
    }
  }
  return reply_error("piezosim's HDF5 reading helper got a request it does not know");
}

}  // namespace

std::string helper_program() {
  if (const char* set = std::getenv(kHelperVariable); set != nullptr && *set != '\0') return set;
  // Found from where this library was loaded: beside it in the build tree, in its piezosim/
  // folder (like libpiezosim-mpi.so) in an installation.
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&helper_program), &info) == 0 || info.dli_fname == nullptr) {
    throw Error(std::string("cannot tell where libpiezosim.so was loaded from, to find ") +
                kHelperName + ": set " + kHelperVariable + " to the program");
  }
  const std::filesystem::path dir = std::filesystem::path(info.dli_fname).parent_path();
  const std::filesystem::path beside = dir / kHelperName;
  const std::filesystem::path installed = dir / "piezosim" / kHelperName;
  std::error_code ec;
  if (std::filesystem::exists(beside, ec)) return beside.string();
  if (std::filesystem::exists(installed, ec)) return installed.string();
  throw Error(std::string("cannot find piezosim's HDF5 reading helper ") + kHelperName +
              " (looked for " + beside.string() + " and " + installed.string() +
              "); reinstall piezosim, or set " + kHelperVariable + " to the program");
}

std::unique_ptr<FileAccess> open_in_helper(const std::string& path) {
  auto access = std::make_unique<HelperAccess>(path, helper_program());
  access->await_open();
  return access;
}

int serve(int fd, const std::string& path) {
  std::unique_ptr<FileAccess> file;
  try {
    file = open_direct(path);
  } catch (const std::exception& e) {
    send_message(fd, reply_error(e.what()));
    return 0;
  }
  if (!send_message(fd, MessageOut().u8(static_cast<std::uint8_t>(Status::ok)).bytes())) {
    return 0;
  }
  std::string request;
  while (recv_message(fd, request)) {
    MessageIn in(request);
    bool sent_values = false;
    std::string reply;
    try {
      reply = answer(*file, in, fd, sent_values);
    } catch (const std::exception& e) {
      reply = reply_error(e.what());
    }
    if (!sent_values && !send_message(fd, reply)) break;
  }
  return 0;
}

}  // namespace piezosim::hdf5
