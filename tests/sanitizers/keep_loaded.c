/* Preloaded into the GPU renders of the sanitizer job (scripts/test-sanitizers).
 *
 * eglTerminate makes glvnd dlclose Mesa's driver (swrast_dri.so). Blocks the driver still
 * holds in its own globals are then reachable from nowhere LeakSanitizer scans (the module's
 * data is unmapped), and their allocation stacks point into an unmapped module, so they are
 * reported as "<unknown module>" leaks that no suppression can name. Keeping every library
 * mapped until exit lets LSan scan the driver's globals like any other library's, so only real
 * leaks remain, and any that the driver does own keep symbolized stacks. */
int dlclose(void *handle) {
  (void)handle;
  return 0;
}
