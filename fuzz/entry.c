/* entry.c - libFuzzer's entry point for one target: built with
 * -DFUZZ_TARGET=fuzz_NAME (Makefile, make fuzz). */
#include "fuzz.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    FUZZ_TARGET(data, size);
    return 0;
}
