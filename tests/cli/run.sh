#!/bin/sh
# Runs one shell command line with stderr merged into stdout and prints its exit code last, so
# that a CTest PASS_REGULAR_EXPRESSION checks the message and the exit code together.
sh -c "$1" 2>&1
echo "exit code: $?"
