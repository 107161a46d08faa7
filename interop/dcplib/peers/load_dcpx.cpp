// Loads slave descriptions with DCPLib's reader (github.com/modelica/DCPLib,
// DcpSlaveDescriptionReader.hpp), as a rig or master built on DCPLib would.
// usage: dcplib_load_dcpx FILE...   prints "ok FILE" or "refused FILE: why" per file; exits 1
// if any was refused.
#include <dcp/xml/DcpSlaveDescriptionReader.hpp>
#include <cstdio>

int main(int argc, char **argv) {
    int refused = 0;
    for (int i = 1; i < argc; i++) {
        try {
            std::shared_ptr<SlaveDescription_t> d = readSlaveDescription(argv[i]);
            if (d == nullptr) {
                std::printf("refused %s: the reader returned nothing\n", argv[i]);
                refused++;
            } else {
                std::printf("ok %s (%zu variables)\n", argv[i], d->Variables.size());
            }
        } catch (std::exception &e) {
            std::printf("refused %s: %s\n", argv[i], e.what());
            refused++;
        }
    }
    return refused == 0 ? 0 : 1;
}
