#include <slump/common/external_script.h>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <iostream>

extern char **environ;

namespace slump
{
  std::string find_installed_script(const std::string &name)
  {
    std::error_code error;
    const auto exe = std::filesystem::read_symlink("/proc/self/exe", error);
    if (error)
      return "";
    const auto script
      = exe.parent_path().parent_path() / "share" / "slump" / name;
    return std::filesystem::exists(script, error) ? script.string() : "";
  }

  int run_without_shell(const std::vector<std::string> &arguments)
  {
    if (arguments.empty())
      return -1;
    std::vector<char *> argv;
    for (const auto &a : arguments)
      argv.push_back(const_cast<char *>(a.c_str()));
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(
      &actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    pid_t      pid = 0;
    const bool started
      = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ)
        == 0;
    posix_spawn_file_actions_destroy(&actions);
    if (!started)
      return -1;
    int status = 0;
    while (waitpid(pid, &status, 0) < 0)
      if (errno != EINTR)
        return -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  void run_plot_script(const std::string &program,
                       const std::string &python,
                       const std::string &script,
                       const std::string &directory)
  {
    const std::string path = script.find('/') == std::string::npos
                               ? find_installed_script(script)
                               : script;
    if (path.empty() || !std::filesystem::exists(path))
      std::cerr << program << ": warning: no PNG: the plot script " << script
                << " is not installed next to " << program << " (share/slump/)"
                << std::endl;
    else if (run_without_shell({python, path, directory}) != 0)
      std::cerr << program << ": warning: the plot script failed (" << python
                << " " << path << " " << directory << ")" << std::endl;
  }
} // namespace slump
