/* A stand-in for Windows 10's bcryptprimitives.dll, for running the Windows host under Wine 8,
 * which lacks it: ProcessPrng, the one function Rust's standard library imports from it (for the
 * random keys of its hash maps), filled from RtlGenRandom (advapi32's SystemFunction036).
 * For the tests only: it never goes into an FMU, whose DLL needs no such thing. */
#include <windows.h>

BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length);

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length)
{
    while (length > 0) {
        ULONG chunk = length > 0x40000000 ? 0x40000000 : (ULONG)length;
        if (!SystemFunction036(data, chunk))
            return FALSE;
        data += chunk;
        length -= chunk;
    }
    return TRUE;
}
