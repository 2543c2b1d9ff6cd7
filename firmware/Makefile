# Arduino Mega 2560 firmware for the cotton rover, built with avr-gcc (no IDE), plus the simavr
# harness and its proof test.
#   make -C firmware BUILD_DIR=<repo>/.ws/firmware          # both images + size check + harness
#   make -C firmware BUILD_DIR=<repo>/.ws/firmware sim-test # run the proof against the images
# Outputs: $(BUILD_DIR)/drive_controller.{elf,hex}, manipulator_controller.{elf,hex},
#          simavr_harness, sim_proof.

FW_DIR := $(patsubst %/,%,$(dir $(abspath $(lastword $(MAKEFILE_LIST)))))
REPO := $(abspath $(FW_DIR)/..)
BUILD_DIR ?= $(REPO)/.ws/firmware
override BUILD_DIR := $(abspath $(BUILD_DIR))

ARDUINO_AVR ?= /usr/share/arduino/hardware/arduino/avr
CORE_DIR := $(ARDUINO_AVR)/cores/arduino
VARIANT_DIR := $(ARDUINO_AVR)/variants/mega

CC := avr-gcc
CXX := avr-g++
AR := avr-gcc-ar
OBJCOPY := avr-objcopy
SIZE := avr-size
HOST_CC ?= cc
HOST_CXX ?= c++

# Mega 2560: 256 KiB flash of which the stk500v2 bootloader keeps 8 KiB; 8 KiB SRAM.
FLASH_LIMIT := 253952
RAM_LIMIT := 8192

MCU_FLAGS := -mmcu=atmega2560 -DF_CPU=16000000L -DARDUINO=10807 -DARDUINO_AVR_MEGA2560 \
             -DARDUINO_ARCH_AVR -DDECIMAL_DIG=__DECIMAL_DIG__
COMMON_FLAGS := $(MCU_FLAGS) -Os -g -ffunction-sections -fdata-sections -MMD \
                -I$(CORE_DIR) -I$(VARIANT_DIR)
CORE_CFLAGS := $(COMMON_FLAGS) -std=gnu11 -w
CORE_CXXFLAGS := $(COMMON_FLAGS) -std=gnu++11 -fno-exceptions -fno-rtti -fno-threadsafe-statics -w
FW_CXXFLAGS := $(COMMON_FLAGS) -std=gnu++11 -fno-exceptions -fno-rtti -fno-threadsafe-statics \
               -Wall -Wextra -I$(REPO)/include -I$(FW_DIR)/common
LDFLAGS := -mmcu=atmega2560 -Os -Wl,--gc-sections

CORE_SRC := $(wildcard $(CORE_DIR)/*.c $(CORE_DIR)/*.cpp $(CORE_DIR)/*.S)
CORE_OBJ := $(patsubst $(CORE_DIR)/%,$(BUILD_DIR)/core/%.o,$(CORE_SRC))
PROTO_SRC := $(wildcard $(REPO)/src/protocol/*.cpp)
COMMON_SRC := $(wildcard $(FW_DIR)/common/*.cpp)
LIB_OBJ := $(patsubst $(REPO)/src/protocol/%.cpp,$(BUILD_DIR)/protocol/%.o,$(PROTO_SRC)) \
           $(patsubst $(FW_DIR)/common/%.cpp,$(BUILD_DIR)/common/%.o,$(COMMON_SRC))
IMAGES := drive_controller manipulator_controller

SIMAVR_OK := $(shell pkg-config --exists simavr 2>/dev/null && echo yes)
SIMAVR_CFLAGS := $(shell pkg-config --cflags simavr 2>/dev/null)
SIMAVR_LIBS := $(shell pkg-config --libs simavr 2>/dev/null) -lelf -lutil -lpthread

.PHONY: all firmware size harness sim-test clean
.SECONDARY:
all: firmware size harness

firmware: $(foreach i,$(IMAGES),$(BUILD_DIR)/$(i).elf $(BUILD_DIR)/$(i).hex)

$(BUILD_DIR)/core/%.c.o: $(CORE_DIR)/%.c
	@mkdir -p $(dir $@)
	$(CC) $(CORE_CFLAGS) -c $< -o $@
$(BUILD_DIR)/core/%.cpp.o: $(CORE_DIR)/%.cpp
	@mkdir -p $(dir $@)
	$(CXX) $(CORE_CXXFLAGS) -c $< -o $@
$(BUILD_DIR)/core/%.S.o: $(CORE_DIR)/%.S
	@mkdir -p $(dir $@)
	$(CC) $(COMMON_FLAGS) -x assembler-with-cpp -c $< -o $@
$(BUILD_DIR)/core.a: $(CORE_OBJ)
	rm -f $@
	avr-ar rcs $@ $^

$(BUILD_DIR)/protocol/%.o: $(REPO)/src/protocol/%.cpp
	@mkdir -p $(dir $@)
	$(CXX) $(FW_CXXFLAGS) -c $< -o $@
$(BUILD_DIR)/common/%.o: $(FW_DIR)/common/%.cpp
	@mkdir -p $(dir $@)
	$(CXX) $(FW_CXXFLAGS) -c $< -o $@
$(BUILD_DIR)/drive_controller/main.o: $(FW_DIR)/drive_controller/drive_controller.cpp
	@mkdir -p $(dir $@)
	$(CXX) $(FW_CXXFLAGS) -c $< -o $@
$(BUILD_DIR)/manipulator_controller/main.o: $(FW_DIR)/manipulator_controller/manipulator_controller.cpp
	@mkdir -p $(dir $@)
	$(CXX) $(FW_CXXFLAGS) -c $< -o $@

$(BUILD_DIR)/%.elf: $(BUILD_DIR)/%/main.o $(LIB_OBJ) $(BUILD_DIR)/core.a
	$(CC) $(LDFLAGS) -o $@ $(BUILD_DIR)/$*/main.o $(LIB_OBJ) $(BUILD_DIR)/core.a -lm
$(BUILD_DIR)/%.hex: $(BUILD_DIR)/%.elf
	$(OBJCOPY) -O ihex -R .eeprom $< $@

# Flash = .text + .data, static RAM = .data + .bss; fail over the Mega's limits.
size: firmware
	@for i in $(IMAGES); do \
	  set -- $$($(SIZE) $(BUILD_DIR)/$$i.elf | tail -1); \
	  flash=$$(($$1 + $$2)); ram=$$(($$2 + $$3)); \
	  printf '%-24s flash %6d / %d bytes (%d%%)  RAM %5d / %d bytes (%d%%)\n' $$i $$flash \
	    $(FLASH_LIMIT) $$((flash * 100 / $(FLASH_LIMIT))) $$ram $(RAM_LIMIT) $$((ram * 100 / $(RAM_LIMIT))); \
	  if [ $$flash -gt $(FLASH_LIMIT) ] || [ $$ram -gt $(RAM_LIMIT) ]; then \
	    echo "ERROR: $$i exceeds the ATmega2560 limits" >&2; exit 1; fi; \
	done

ifeq ($(SIMAVR_OK),yes)
harness: $(BUILD_DIR)/simavr_harness $(BUILD_DIR)/sim_proof
$(BUILD_DIR)/simavr_harness: $(FW_DIR)/simavr/simavr_harness.c
	@mkdir -p $(dir $@)
	$(HOST_CC) -O2 -Wall -Wextra $(SIMAVR_CFLAGS) -o $@ $< $(SIMAVR_LIBS)
$(BUILD_DIR)/sim_proof: $(FW_DIR)/simavr/sim_proof.cpp $(PROTO_SRC)
	@mkdir -p $(dir $@)
	$(HOST_CXX) -std=c++14 -O2 -Wall -Wextra -I$(REPO)/include -o $@ $^
sim-test: all
	$(BUILD_DIR)/sim_proof $(BUILD_DIR)
else
harness:
	@echo "simavr not found (apt-get install simavr libsimavr-dev libelf-dev): harness skipped"
sim-test:
	@echo "simavr not found: sim-test skipped" >&2; exit 1
endif

clean:
	rm -rf $(BUILD_DIR)

-include $(shell find $(BUILD_DIR) -name '*.d' 2>/dev/null)
