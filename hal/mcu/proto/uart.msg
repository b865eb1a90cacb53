# The UART protocol between the firmware (hal/mcu) and the PIL bridge: the
# one definition. scripts/uartgen.py generates the firmware's C structs and
# codecs from it (build/<target>/gen/uart/mcu_uart.{h,c}); the Python codec
# (tools/it2lab/mcu/uart.py) reads it at import. Change `version` with any
# change to what goes on the wire.
#
# A frame on the wire:
#   sync      the two sync bytes
#   type      the message's id
#   len       payload bytes, 0..max_payload
#   payload   len bytes: the message's fields in order, little-endian,
#             floats as IEEE-754 bits, no padding
#   crc       u32, CRC-32 (zlib's, firmware/common/it2_crc32.h) of type,
#             len and payload
#
# Lines: `key value` settings; `import HEADER NAME...` takes integer
# defines (`#define NAME <decimal>`) that fields' counts use; `bits NAME`
# then indented `FLAG VALUE` lines, a set of flags (C: MCU_NAME_FLAG);
# `message NAME ID from SENDER [as STRUCT [in HEADER]]` then its fields,
# indented, `TYPE NAME[COUNT] [BITS]`. TYPE is u8, i8, u16, i16, u32,
# i32, u64, i64 or f32; a last field `bytes NAME` is the rest of the
# payload, up to what the receiver takes. The C struct of a message is
# mcu_<name>, or mcu_<name>_head (its fields before the bytes) for one
# ending in bytes, unless `as` names another; `in HEADER` says it is that
# header's (not generated: checked field by field at compile time).
# HEADER paths are from the repository's root. `#` starts a comment; an
# indented comment line goes on with the one above.

version 6
sync 0xA5 0x5A
max_payload 120         # largest payload either side sends; LOG is cut to fit
rx_max 100              # largest the firmware takes (its receive buffer): a FRAME
crc crc32

import hal/include/hal.h HAL_BEAMS HAL_ACTIONS

bits CFG                # CONFIG flags: what the image does with its flash
    LOAD 0x01           # start from the parameters stored in flash (those
                        # just uploaded, if any): a run that cannot load
                        # them is refused
    SAVE 0x02           # store the parameters in flash at the end

message HELLO 0x01 from mcu             # repeated until CONFIG comes
    u32 version                         # this file's version
    u32 rx_max                          # the largest payload it takes

message CONFIG 0x02 from bridge
    u8 flags CFG
    bytes run                           # the run's settings in the wire form of
                                        # the options table (firmware/app/
                                        # it2_options.h), `it2nav config --wire`

message FRAME 0x03 from bridge as hal_frame in hal/include/hal.h
    i64 utime
    i32 seq
    i32 episode
    i32 step
    f32 ranges_m[HAL_BEAMS]
    f32 range_max_m
    f32 goal_dist_m
    f32 goal_angle_rad
    u8 eval
    u8 collision
    u8 goal_reached
    u8 timeout
    u8 done

message COMMAND 0x04 from mcu as hal_command in hal/include/hal.h
    i64 utime
    i32 seq
    f32 left_mps
    f32 right_mps
    i32 action
    f32 q[HAL_ACTIONS]
    f32 reward
    i32 errors

message LOG 0x05 from mcu
    i32 value
    bytes text                          # the message, no terminator

message BYE 0x06 from mcu               # the end of the run
    i32 result                          # 0, or the error that ended it
    u32 frames                          # new frames delivered to the control loop
    u32 repeats                         # repeated frames answered from the cache
    u32 stale                           # frames older than the last one, ignored
    u32 corrupt                         # frames dropped: bad CRC, length or sync
    u32 ignored                         # well-formed frames of no use in this state
    u32 stack_bytes                     # stack high-water mark (painted stack)
    u32 updates                         # learning steps the agent took
    u32 refused                         # learning steps the model refused
    u32 step_ticks_max                  # longest control step, board clock ticks
    u32 clock_hz                        # board clock rate of those ticks
    i32 params                          # loading/storing the parameters, 0 = none

message PARAMS 0x07 from bridge         # a piece of a parameter blob
                                        # (firmware/params/it2_blob.h), before CONFIG
    u32 total                           # the whole blob's size
    u32 off                             # where this piece goes
    bytes data                          # its bytes, at least one

message PARAMS_ACK 0x08 from mcu        # the answer to each PARAMS
    i32 result                          # 0, or the error that ended the upload
    u32 taken                           # bytes taken: where the next piece starts

message READY 0x09 from mcu             # the answer to a CONFIG it acts on
    i32 result                          # 0: the run starts; else it is refused
                                        # (the motors stopped, BYE follows)
    i32 params                          # the parameters' load result (0 also
                                        # when none was asked)
