// The arm and gripper controller's side of the manipulator's serial line, for an Arduino-class
// board (Uno, Nano, Leonardo; 115200 baud on the USB serial port). The protocol is
// src/devices/manipulator_protocol.h's and the README's table ("The manipulator's serial line"):
//
//   $BODY*HH\r\n   BODY comma-separated, HH the XOR of BODY's bytes in two upper-case hex digits
//   in:  HELLO,1   HB,<n>   ARM,<0|1>   NEEDLES,<0|1>
//   out: HELLO,1,<firmware>   HB,<n> every 200 ms   STATE,<arm %>,<switch A>,<switch B>,<needles> every 50 ms
//
// Without the companion's heartbeat for 1 s the arm retracts and the needles disarm. The pins
// below are one wiring: a hobby servo extends the arm, the basket's two limit switches pull their
// pins to ground, a relay or MOSFET arms the popper's needles.
#include <Servo.h>

const int kProtocolVersion = 1;
const char* kFirmware = "interceptor-manipulator-1.0";
const int kArmServoPin = 9, kSwitchAPin = 2, kSwitchBPin = 3, kNeedlesPin = 7;
const int kArmRetractedUs = 1000, kArmExtendedUs = 2000;  // the servo's pulse at 0 % and 100 %
const unsigned long kSilenceMs = 1000, kHeartbeatMs = 200, kStateMs = 50;
const int kArmStepPercent = 5;  // per 50 ms: the arm takes about 1 s end to end

Servo arm;
char line[81];
int line_length = 0;
bool line_overflow = false, hello = false, needles = false;
int arm_percent = 0, arm_setpoint = 0;
unsigned long heard_ms = 0, beat_ms = 0, state_ms = 0;
unsigned int beats = 0;

byte Checksum(const char* body, int n) {
  byte x = 0;
  for (int i = 0; i < n; ++i) x ^= (byte)body[i];
  return x;
}

void Send(const char* body) {
  char tail[6];
  snprintf(tail, sizeof tail, "*%02X\r\n", Checksum(body, strlen(body)));
  Serial.print('$');
  Serial.print(body);
  Serial.print(tail);
}

int HexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

// One received line without its \r\n: checked, then obeyed; a garbled one is ignored.
void OnLine(char* s, int n) {
  if (n < 4 || s[0] != '$' || s[n - 3] != '*') return;
  const int hi = HexDigit(s[n - 2]), lo = HexDigit(s[n - 1]);
  if (hi < 0 || lo < 0 || Checksum(s + 1, n - 4) != hi * 16 + lo) return;
  s[n - 3] = '\0';
  const char* body = s + 1;
  heard_ms = millis();
  if (strncmp(body, "HELLO,", 6) == 0) {
    hello = true;
    char reply[48];
    snprintf(reply, sizeof reply, "HELLO,%d,%s", kProtocolVersion, kFirmware);
    Send(reply);
  } else if (strcmp(body, "ARM,1") == 0) {
    arm_setpoint = 100;
  } else if (strcmp(body, "ARM,0") == 0) {
    arm_setpoint = 0;
  } else if (strcmp(body, "NEEDLES,1") == 0) {
    needles = true;
  } else if (strcmp(body, "NEEDLES,0") == 0) {
    needles = false;
  }  // HB: heard_ms is all it needs
}

void setup() {
  Serial.begin(115200);
  pinMode(kSwitchAPin, INPUT_PULLUP);
  pinMode(kSwitchBPin, INPUT_PULLUP);
  pinMode(kNeedlesPin, OUTPUT);
  digitalWrite(kNeedlesPin, LOW);
  arm.attach(kArmServoPin);
  arm.writeMicroseconds(kArmRetractedUs);
}

void loop() {
  while (Serial.available() > 0) {
    const char c = Serial.read();
    if (c == '\n') {
      if (line_length > 0 && line[line_length - 1] == '\r') --line_length;
      line[line_length] = '\0';
      if (!line_overflow) OnLine(line, line_length);
      line_length = 0;
      line_overflow = false;
    } else if (line_length >= 80) {
      line_overflow = true;
    } else {
      line[line_length++] = c;
    }
  }
  const unsigned long now = millis();
  if (hello && now - heard_ms > kSilenceMs) arm_setpoint = 0, needles = false;  // the companion is gone
  digitalWrite(kNeedlesPin, needles ? HIGH : LOW);
  if (now - state_ms >= kStateMs) {
    state_ms = now;
    if (arm_percent < arm_setpoint) arm_percent = min(arm_setpoint, arm_percent + kArmStepPercent);
    if (arm_percent > arm_setpoint) arm_percent = max(arm_setpoint, arm_percent - kArmStepPercent);
    arm.writeMicroseconds(kArmRetractedUs + (long)(kArmExtendedUs - kArmRetractedUs) * arm_percent / 100);
    if (hello) {
      char state[32];
      snprintf(state, sizeof state, "STATE,%d,%d,%d,%d", arm_percent, digitalRead(kSwitchAPin) == LOW,
               digitalRead(kSwitchBPin) == LOW, needles ? 1 : 0);
      Send(state);
    }
  }
  if (hello && now - beat_ms >= kHeartbeatMs) {
    beat_ms = now;
    char beat[16];
    snprintf(beat, sizeof beat, "HB,%u", beats++);
    Send(beat);
  }
}
