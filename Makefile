# Development entry points. The venv comes from tools/bootstrap.sh (ROS 2 Jazzy
# from PyPI wheels, see shared/docs/ros-from-pypi.md).
PY := .venv/bin/python

# DDS must stay on this machine: shared memory only (Fast DDS opens no IP
# socket), no static peers, default middleware (any other RMW exits with 102).
DDS_UNSET := -u ROS_STATIC_PEERS -u ROS_LOCALHOST_ONLY -u RMW_IMPLEMENTATION
TEST_ENV := env $(DDS_UNSET) FASTDDS_BUILTIN_TRANSPORTS=SHM ROS_AUTOMATIC_DISCOVERY_RANGE=SYSTEM_DEFAULT
DEMO_ENV := $(TEST_ENV)

.PHONY: setup test demo clean-venv

setup:
	bash tools/bootstrap.sh

test: setup
	$(TEST_ENV) $(PY) -m pytest -q test

demo: setup
	$(DEMO_ENV) .venv/bin/uge-mpc demo

clean-venv:
	rm -rf .venv
