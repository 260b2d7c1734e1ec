# Run by ctest in place of the browser tests when configure found no node: fail, and say how to fix it.
message(FATAL_ERROR "e2e.browser: node was not found when the build was configured. Run tools/setup-web "
  "(installs Debian's nodejs and chromium, the npm packages, and builds tools/web/dist), then re-run cmake.")
