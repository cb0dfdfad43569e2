/* The softgrip wire protocol v3 (docs/protocol.md) for C: constants and one message struct.
 * Shared by the board firmware and the host (cpp/src/io wraps this codec), so the tree has
 * one codec. C11, no heap, no OS. */
#ifndef SG_PROTOCOL_H
#define SG_PROTOCOL_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define SG_PROTOCOL_VERSION 3u
#define SG_MAX_CHANNELS 16
#define SG_HEADER_SIZE 5u
#define SG_CRC_SIZE 4u
#define SG_SENSOR_FIXED 7u /* board_time_us u32, status u16, channels u8 */
#define SG_VALVE_FIXED 1u  /* channels u8 */
#define SG_HELLO_ACK_FIXED 9u /* version u16, 3 channel counts u8, reserved u8, sample_rate_hz u16, target length u8 */
#define SG_MAX_TARGET 24u     /* the board's build target: printable ASCII, no space */
#define SG_MAX_PAYLOAD (SG_SENSOR_FIXED + 4u * SG_MAX_CHANNELS)
#define SG_MAX_PACKET (SG_HEADER_SIZE + SG_MAX_PAYLOAD + SG_CRC_SIZE)
#define SG_COBS_MAX_ENCODED_SIZE(n) ((n) + (n) / 254u + 1u)
#define SG_MAX_FRAME (SG_COBS_MAX_ENCODED_SIZE(SG_MAX_PACKET) + 1u) /* with the 0x00 delimiter */

enum sg_type {
  SG_HELLO = 0x01,
  SG_HELLO_ACK = 0x02,
  SG_SENSOR_FRAME = 0x10,
  SG_VALVE_COMMAND = 0x20,
  SG_VENT = 0x21,
  SG_HEARTBEAT = 0x30,
  SG_ERROR = 0x3F
};

enum sg_status {
  SG_STATUS_ADC_OVERRUN = 1u << 0,
  SG_STATUS_VENTED = 1u << 1,
  SG_STATUS_INVALID = 1u << 2,
  SG_STATUS_DEFINED = 0x7u /* bits 3-15 reserved: a frame with one set is refused */
};

enum sg_board_state { SG_STATE_IDLE = 0, SG_STATE_STREAMING = 1, SG_STATE_VENTED = 2, SG_STATE_FAULT = 3 };

/* Why a frame was refused, in the order the decoder checks (docs/protocol.md). */
enum sg_reject {
  SG_OK = 0,
  SG_OVERLONG,
  SG_BAD_COBS,
  SG_TOO_SHORT,
  SG_BAD_CRC,
  SG_UNKNOWN_TYPE,
  SG_BAD_LENGTH,
  SG_BAD_FIELD,
  SG_REJECT_COUNT
};

typedef struct {
  uint16_t version, flags;
} sg_hello;
typedef struct {
  uint16_t version;
  uint8_t n_flex, n_pressure, n_valves;
  uint16_t sample_rate_hz;
  char target[SG_MAX_TARGET + 1]; /* NUL-terminated; "" for a board that does not say */
} sg_hello_ack;
typedef struct {
  uint32_t board_time_us;
  uint16_t status;
  uint8_t channels;
  uint16_t flex[SG_MAX_CHANNELS], pressure[SG_MAX_CHANNELS]; /* beyond `channels`: 0 */
} sg_sensor_frame;
typedef struct {
  uint8_t channels;
  uint16_t valve[SG_MAX_CHANNELS];
} sg_valve_command;
typedef struct {
  uint32_t time_us;
  uint8_t state, error_count;
} sg_heartbeat;
typedef struct {
  uint16_t code, detail;
} sg_error;

/* One message: its type (enum sg_type), the sender's seq and the payload of that type. */
typedef struct {
  uint8_t type;
  uint16_t seq;
  union {
    sg_hello hello;
    sg_hello_ack hello_ack;
    sg_sensor_frame sensor;
    sg_valve_command valve;
    sg_heartbeat heartbeat;
    sg_error error;
  } u;
} sg_msg;

#ifdef __cplusplus
}
#endif
#endif
