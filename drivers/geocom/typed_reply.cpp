// typed_reply.cpp: the reply rule shared by every typed RPC (rc_com, rc severity, parameter count).
#include "drivers/geocom/typed_reply.hpp"

namespace gyrorts::geocom {

result<void> check_reply(const reply& message, std::size_t count) {
  if (message.rc_com != 0) return make_rc_error(message.rc_com);
  if (rc_severity(message.rc) == severity::error) return make_rc_error(message.rc);
  if (message.params.size() < count) return make_error_code(client_errc::missing_params);
  return {};
}

result<rc_reply> parse_rc_only(const reply& message) {
  if (auto ok = check_reply(message, 0); !ok) return fail<rc_reply>(ok.error());
  return rc_reply{message.rc};
}

}  // namespace gyrorts::geocom
