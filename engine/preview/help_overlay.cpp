#include "preview/help_overlay.h"

#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_vulkan.h>
#include <imgui.h>

#include <filesystem>
#include <string>

#include "core/error.h"
#include "preview/swapchain.h"
#include "vulkan/check.h"
#include "vulkan/context.h"

namespace vkm {
namespace {

// imgui's backend reports results through a plain function; a failure becomes vkmarch's error.
void checkImguiResult(VkResult result) {
  if (result < 0) fail(ErrorKind::Device, std::string("imgui's Vulkan backend: a call failed with ") + vkResultName(result));
}

constexpr const char* kFontFile = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";  // fonts-dejavu-core

// The pixels are already in the image: load them, draw over them, hand the image to present.
VkRenderPass overlayRenderPass(const Context& ctx, VkFormat format) {
  VkAttachmentDescription colour{};
  colour.format = format;
  colour.samples = VK_SAMPLE_COUNT_1_BIT;
  colour.loadOp = VK_ATTACHMENT_LOAD_OP_LOAD;
  colour.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  colour.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
  colour.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  colour.initialLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
  colour.finalLayout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
  VkAttachmentReference reference{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
  VkSubpassDescription subpass{};
  subpass.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
  subpass.colorAttachmentCount = 1;
  subpass.pColorAttachments = &reference;
  // The copy's writes are done before the attachment is loaded and blended over.
  VkSubpassDependency afterCopy{};
  afterCopy.srcSubpass = VK_SUBPASS_EXTERNAL;
  afterCopy.dstSubpass = 0;
  afterCopy.srcStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
  afterCopy.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
  afterCopy.dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
  afterCopy.dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
  VkRenderPassCreateInfo passInfo{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
  passInfo.attachmentCount = 1;
  passInfo.pAttachments = &colour;
  passInfo.subpassCount = 1;
  passInfo.pSubpasses = &subpass;
  passInfo.dependencyCount = 1;
  passInfo.pDependencies = &afterCopy;
  VkRenderPass pass = VK_NULL_HANDLE;
  VKM_CHECK(vkCreateRenderPass(ctx.device(), &passInfo, nullptr, &pass));
  return pass;
}

// One combined image sampler: the font atlas.
VkDescriptorPool fontDescriptorPool(const Context& ctx) {
  VkDescriptorPoolSize fontSampler{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1};
  VkDescriptorPoolCreateInfo poolInfo{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  poolInfo.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;
  poolInfo.maxSets = 1;
  poolInfo.poolSizeCount = 1;
  poolInfo.pPoolSizes = &fontSampler;
  VkDescriptorPool pool = VK_NULL_HANDLE;
  VKM_CHECK(vkCreateDescriptorPool(ctx.device(), &poolInfo, nullptr, &pool));
  return pool;
}

}  // namespace

HelpOverlay::HelpOverlay(const Context& ctx, GLFWwindow* window, const Swapchain& swapchain)
    : ctx_(ctx), swapchain_(swapchain) {
  if (!swapchain.drawable()) fail(ErrorKind::Device, "the window surface's images cannot be drawn on (no help overlay)");
  try {
    renderPass_ = overlayRenderPass(ctx, swapchain.format());
    descriptorPool_ = fontDescriptorPool(ctx);
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;  // no imgui.ini in the user's folder
    io.LogFilename = nullptr;
    std::error_code ec;
    if (std::filesystem::exists(kFontFile, ec)) io.Fonts->AddFontFromFileTTF(kFontFile, 15.0f);
    ImGui::StyleColorsDark();
    // No callbacks: the overlay takes no input, and the preview's own key queue stays whole.
    glfwReady_ = ImGui_ImplGlfw_InitForVulkan(window, false);
    if (!glfwReady_) fail(ErrorKind::Device, "imgui could not attach to the preview window");
    ImGui_ImplVulkan_InitInfo init{};
    init.Instance = ctx.instance();
    init.PhysicalDevice = ctx.physicalDevice();
    init.Device = ctx.device();
    init.QueueFamily = ctx.queueFamily();
    init.Queue = ctx.queue();
    init.PipelineCache = ctx.pipelineCache();
    init.DescriptorPool = descriptorPool_;
    init.MinImageCount = std::max(2u, swapchain.minImageCount());
    init.ImageCount = std::max(init.MinImageCount, uint32_t(swapchain.images().size()));
    init.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
    init.CheckVkResultFn = checkImguiResult;
    backendReady_ = ImGui_ImplVulkan_Init(&init, renderPass_);
    if (!backendReady_) fail(ErrorKind::Device, "imgui's Vulkan backend did not start");
    ctx.submitAndWait([](VkCommandBuffer cmd) { ImGui_ImplVulkan_CreateFontsTexture(cmd); });
    ImGui_ImplVulkan_DestroyFontUploadObjects();
  } catch (...) {
    release();
    throw;
  }
}

HelpOverlay::~HelpOverlay() { release(); }

void HelpOverlay::release() {
  vkDeviceWaitIdle(ctx_.device());
  if (backendReady_) ImGui_ImplVulkan_Shutdown();
  if (glfwReady_) ImGui_ImplGlfw_Shutdown();
  if (ImGui::GetCurrentContext()) ImGui::DestroyContext();
  backendReady_ = glfwReady_ = false;
  destroyTargets();
  if (descriptorPool_) vkDestroyDescriptorPool(ctx_.device(), descriptorPool_, nullptr);
  if (renderPass_) vkDestroyRenderPass(ctx_.device(), renderPass_, nullptr);
  descriptorPool_ = VK_NULL_HANDLE;
  renderPass_ = VK_NULL_HANDLE;
}

void HelpOverlay::createTargets() {
  for (VkImage image : swapchain_.images()) {
    VkImageViewCreateInfo viewInfo{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    viewInfo.image = image;
    viewInfo.viewType = VK_IMAGE_VIEW_TYPE_2D;
    viewInfo.format = swapchain_.format();
    viewInfo.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    VkImageView view = VK_NULL_HANDLE;
    VKM_CHECK(vkCreateImageView(ctx_.device(), &viewInfo, nullptr, &view));
    views_.push_back(view);
    VkFramebufferCreateInfo fbInfo{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
    fbInfo.renderPass = renderPass_;
    fbInfo.attachmentCount = 1;
    fbInfo.pAttachments = &view;
    fbInfo.width = swapchain_.width();
    fbInfo.height = swapchain_.height();
    fbInfo.layers = 1;
    VkFramebuffer framebuffer = VK_NULL_HANDLE;
    VKM_CHECK(vkCreateFramebuffer(ctx_.device(), &fbInfo, nullptr, &framebuffer));
    framebuffers_.push_back(framebuffer);
  }
  targetsFor_ = swapchain_.recreations();
}

void HelpOverlay::destroyTargets() {
  for (VkFramebuffer f : framebuffers_) vkDestroyFramebuffer(ctx_.device(), f, nullptr);
  for (VkImageView v : views_) vkDestroyImageView(ctx_.device(), v, nullptr);
  framebuffers_.clear();
  views_.clear();
  targetsFor_ = ~0u;
}

void HelpOverlay::build(const std::vector<std::string>& keys, const std::vector<std::string>& status) {
  ImGui_ImplVulkan_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
  ImGui::SetNextWindowPos(ImVec2(10, 10));
  ImGui::SetNextWindowBgAlpha(0.7f);
  const ImGuiWindowFlags flags = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize |
                                 ImGuiWindowFlags_NoInputs | ImGuiWindowFlags_NoSavedSettings |
                                 ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoNav;
  if (ImGui::Begin("vkmarch help", nullptr, flags)) {
    for (const std::string& line : keys) ImGui::TextUnformatted(line.c_str());
    ImGui::Separator();
    for (const std::string& line : status) ImGui::TextUnformatted(line.c_str());
  }
  ImGui::End();
  ImGui::Render();
}

void HelpOverlay::record(VkCommandBuffer cmd, uint32_t index) {
  if (targetsFor_ != swapchain_.recreations()) {
    destroyTargets();  // the swapchain was rebuilt: its images are new (present waited for idle)
    createTargets();
  }
  VkRenderPassBeginInfo begin{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
  begin.renderPass = renderPass_;
  begin.framebuffer = framebuffers_.at(index);
  begin.renderArea.extent = {swapchain_.width(), swapchain_.height()};
  vkCmdBeginRenderPass(cmd, &begin, VK_SUBPASS_CONTENTS_INLINE);
  ImGui_ImplVulkan_RenderDrawData(ImGui::GetDrawData(), cmd);
  vkCmdEndRenderPass(cmd);
}

}  // namespace vkm
