"""The MCU image's side of it2lab: its UART protocol and error codes."""
