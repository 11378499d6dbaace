// Keyboard teleop for the holonomic robot: publishes geometry_msgs/Twist on cmd_vel at ~rate_hz.
// Usage: rosrun entropy_explorer teleop_keyboard [_speed_mps:=0.5] [_max_speed_mps:=1.0]
//        [_key_timeout_s:=0.6] [_rate_hz:=10]
#include <geometry_msgs/Twist.h>
#include <poll.h>
#include <ros/ros.h>
#include <termios.h>
#include <unistd.h>

#include <cstdio>
#include <string>

#include "entropy_explorer/core/control/teleop_keymap.h"
#include "entropy_explorer/ros/params.h"

namespace {

// Puts the terminal in raw mode for the lifetime of the object and restores it afterwards.
class RawTerminal {
 public:
  RawTerminal() {
    ok_ = isatty(STDIN_FILENO) && tcgetattr(STDIN_FILENO, &saved_) == 0;
    if (!ok_) return;
    termios raw = saved_;
    raw.c_lflag &= ~(ICANON | ECHO | ISIG);
    raw.c_cc[VMIN] = 0;
    raw.c_cc[VTIME] = 0;
    tcsetattr(STDIN_FILENO, TCSANOW, &raw);
  }
  ~RawTerminal() {
    if (ok_) tcsetattr(STDIN_FILENO, TCSANOW, &saved_);
  }
  bool ok() const { return ok_; }

 private:
  termios saved_{};
  bool ok_ = false;
};

std::string ReadKeyBytes(int timeout_ms) {
  pollfd pfd{STDIN_FILENO, POLLIN, 0};
  if (poll(&pfd, 1, timeout_ms) <= 0) return {};
  char buf[8];
  const ssize_t n = read(STDIN_FILENO, buf, sizeof(buf));
  return n > 0 ? std::string(buf, static_cast<size_t>(n)) : std::string();
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "teleop_keyboard", ros::init_options::NoSigintHandler);
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  entropy_explorer::control::TeleopConfig config;
  double rate_hz = 10.0;
  entropy_explorer::ValidationErrors errors;
  using entropy_explorer::ros_params::Read;
  Read(pnh, "speed_mps", &config.speed_mps, &errors);
  Read(pnh, "max_speed_mps", &config.max_speed_mps, &errors);
  Read(pnh, "speed_step", &config.speed_step, &errors);
  Read(pnh, "key_timeout_s", &config.key_timeout_s, &errors);
  Read(pnh, "rate_hz", &rate_hz, &errors);
  for (const auto& e : config.Validate()) errors.push_back(e);
  if (!(rate_hz > 0.0 && rate_hz <= 1000.0)) errors.push_back("rate_hz must be in (0, 1000]");
  if (!errors.empty()) {
    for (const auto& e : errors) std::fprintf(stderr, "teleop_keyboard: %s\n", e.c_str());
    return 2;
  }
  RawTerminal terminal;
  if (!terminal.ok()) {
    std::fprintf(stderr, "teleop_keyboard: stdin is not a terminal; run it in a terminal "
                         "(rosrun entropy_explorer teleop_keyboard)\n");
    return 2;
  }
  entropy_explorer::control::TeleopKeymap keys(config);
  ros::Publisher pub = nh.advertise<geometry_msgs::Twist>("cmd_vel", 10);
  std::printf("%s\r\n", entropy_explorer::control::TeleopKeymap::HelpText());
  const int period_ms = static_cast<int>(1000.0 / rate_hz);
  double shown_speed = -1.0;
  while (ros::ok() && !keys.quit()) {
    const std::string bytes = ReadKeyBytes(period_ms);
    const double now = ros::WallTime::now().toSec();
    keys.Press(entropy_explorer::control::TeleopKeymap::Decode(bytes), now);
    const entropy_explorer::Vec2 u = keys.Command(now);
    geometry_msgs::Twist twist;
    twist.linear.x = u.x();
    twist.linear.y = u.y();
    pub.publish(twist);
    if (keys.speed_mps() != shown_speed) {
      shown_speed = keys.speed_mps();
      std::printf("\rspeed %.2f m/s   ", shown_speed);
      std::fflush(stdout);
    }
    ros::spinOnce();
  }
  pub.publish(geometry_msgs::Twist());
  std::printf("\r\n");
  return 0;
}
