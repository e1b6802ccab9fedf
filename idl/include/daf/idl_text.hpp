#pragma once
// The message types' OMG IDL as text, for the tools that hand a schema to
// readers outside the stack: MCAP recordings and the Foxglove bridge give
// each channel's schema as OMG IDL (schemaEncoding "omgidl"). No DDS here.
#include <map>
#include <string>

namespace daf::idl {

// Every .idl file of idl/ by its name, as written (embedded at build time).
const std::map<std::string, std::string>& files();

// One self-contained IDL text defining every message type: each file once,
// after the files it includes, with its #include lines removed (readers of
// schemas have no include path). A type's schema is this text and the
// type's name ("daf_msgs::RgbdFrame").
const std::string& flattened();

}  // namespace daf::idl
