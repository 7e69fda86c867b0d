// Generates the specular pow table (firmware/include/qraster/pow_table.h)
// from the exponent, in double precision on the host.
#pragma once
#include <cstdint>
#include <vector>

#include "qraster/pow_table.h"

namespace qr::host {

struct PowTableData {
    std::vector<uint32_t> values;
    uint8_t step_shift = 1;
    uint16_t exponent = 1;
    double max_error_levels = 0;  // max |table(x) - x^s| * 255 over every Q20 input x in [0, 1]

    PowTable view() const { return PowTable{values.data(), static_cast<uint16_t>(values.size()), step_shift, exponent}; }
};

// The smallest table (largest step) whose error over every Q20 input stays
// within max_error_levels (in 8-bit levels of a full-scale specular term;
// the default is QR_POW_TABLE_ERROR_MILLI / 1000, config.h). The table's
// layout follows QR_POW_METHOD (pow_table.h).
PowTableData make_pow_table(double s, double max_error_levels = QR_POW_TABLE_ERROR_MILLI / 1000.0);

// max |pow_lookup(t, x) - x^s| * 255 over every Q20 input (the method
// selected by QR_POW_METHOD).
double pow_table_max_error(const PowTable& t, double s);

}  // namespace qr::host
