// WamSession's start-up on a bus without an arm: libbarrett's ProductManager runs for real on
// a bus that never answers (no puck replies), so the session must refuse with a message that
// says what is missing, rather than wait or crash. C++14: it implements libbarrett's bus.
#include <s4c/hw/barrett/wam_session.h>

#include <barrett/bus/abstract/communications_bus.h>
#include <barrett/thread/null_mutex.h>

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace s4c {
namespace hw {
namespace {

class SilentBus final : public barrett::bus::CommunicationsBus {
 public:
  barrett::thread::Mutex& getMutex() const override { return mutex_; }
  void open(int) override { open_ = true; }
  void close() override { open_ = false; }
  bool isOpen() const override { return open_; }
  int send(int, const unsigned char*, size_t) const override {
    ++sent;
    return 0;
  }
  int receiveRaw(int&, unsigned char*, size_t&, bool) const override { return 1; }  // would block
  mutable int sent = 0;

 private:
  mutable barrett::thread::NullMutex mutex_;
  bool open_ = false;
};

TEST(WamSession, RefusesABusWithoutASafetyModule) {
  SilentBus bus;
  WamSessionConfig c;
  c.config_file = S4C_BARRETT_CONFIG;
  c.bus = &bus;
  try {
    WamSession session(c);
    FAIL() << "a session started on a bus with no pucks";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no safety module"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(bus.isOpen());
  EXPECT_GE(bus.sent, 31);  // ProductManager asked every puck id for its status
}

TEST(WamSession, RefusesAnArmSizeLibbarrettDoesNotDrive) {
  WamSessionConfig c;
  c.adapter.dof = 5;
  EXPECT_THROW(WamSession{c}, std::runtime_error);
  c.adapter.dof = 7;
  c.adapter.controlled = 8;
  EXPECT_THROW(WamSession{c}, std::runtime_error);
}

}  // namespace
}  // namespace hw
}  // namespace s4c
