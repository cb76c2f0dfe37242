# Processor-in-the-loop (docs/embedded.md, "Processor-in-the-loop"): the
# protocol on the host, then the firmware on QEMU in closed loop with the
# simulated finger, its fault tests and the serial-port path.
set(FINGERSMC_PIL_DIR ${CMAKE_CURRENT_SOURCE_DIR}/embedded)

# ---- the protocol alone (host, no QEMU) -----------------------------------
fingersmc_add_test(test_pil_protocol SOURCES ${FINGERSMC_PIL_DIR}/pil_protocol_test.cpp LABELS "pil")
