# The SocketCAN test VM (tools/vm/): Debian's kernel under qemu TCG with vcan.
#   make vm         fetch the kernel package and build the initramfs into build/vm/ (cached)
#   make test-vcan  only the VM tests: tests/vm/*_test.sh, tests/panels_can/*vcan*_test.sh and
#                   tests/faults/can_bus_off_test.sh
.PHONY: vm test-vcan
vm: deps
	@tools/vm/prepare.sh

test-vcan: deps
	@$(MAKE) --no-print-directory all
	@tools/vm/prepare.sh
	@KEEL_TEST_UNIT_ONLY= KEEL_TEST_FILTER='^(vm/.*_test\.sh|panels_can/.*vcan.*_test\.sh|faults/can_bus_off_test\.sh)$$' tools/test/run_all.sh $(BIN)
