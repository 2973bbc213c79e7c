set(OBSCURA_CLI_SOURCES
  src/cli/main.cpp
)
