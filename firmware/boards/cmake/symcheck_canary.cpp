// Never linked into firmware: the symbol check must reject this object
// (software floating point), which shows the check can fail.
volatile float qr_canary_in = 1.5f;

int qr_canary(int x) { return static_cast<int>(qr_canary_in * static_cast<float>(x)); }
